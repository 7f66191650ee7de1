xof 0303txt 0032
// regression: zero-length arrays of records (no faces, no keys) gave "negative dimensions"
// after a refactor of the record reader; found by the fuzz test
Frame F {
 Mesh points {
  3; 0;0;0;, 1;0;0;, 0;1;0;;
  0;;
  MeshNormals { 0;; 0;; }
 }
}
AnimationSet { Animation { { F } AnimationKey { 0; 0;; } } }
