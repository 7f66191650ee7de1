xof 0303txt 0032
// regression: a face material index near 2**32 with no materials given
Mesh m {
 3; 0;0;0;, 1;0;0;, 0;1;0;;
 1; 3;0,1,2;;
 MeshMaterialList { 4294967295; 1; 4294967294;; }
}
