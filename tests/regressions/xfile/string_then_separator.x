xof 0303txt 0032
// regression: a STRING member is followed by a ";" token, which the value reader must skip
// (first seen on tiny.x: "SkinWeights.nWeights: expected a number (DWORD), found ;")
Frame bone {}
Mesh m {
 3; 0;0;0;, 1;0;0;, 0;1;0;;
 1; 3;0,1,2;;
 SkinWeights {
  "bone";
  3;
  0, 1, 2;
  1.0, 0.5, 0.25;
  1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1;;
 }
}
