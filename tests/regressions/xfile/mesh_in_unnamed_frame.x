xof 0303txt 0032
// regression: a mesh in an unnamed frame is not a top-level mesh (xframe info said so)
Frame {
 Mesh {
  3; 0;0;0;, 1;0;0;, 0;1;0;;
  1; 3;0,1,2;;
 }
}
