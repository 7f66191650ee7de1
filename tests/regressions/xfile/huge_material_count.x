xof 0303txt 0032
// regression: nMaterials is only a count; it must not allocate materials by itself
Mesh m {
 3; 0;0;0;, 1;0;0;, 0;1;0;;
 1; 3;0,1,2;;
 MeshMaterialList { 4294967295; 1; 0;; }
}
