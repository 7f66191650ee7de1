"""A generated .x skeleton of any number of bones (the GPU palette limit's tests)."""
from __future__ import annotations


def many_bones_x(path, bones: int) -> None:
    """A strip of `bones` vertices, vertex i weighted 1.0 to frame B<i>."""
    eye = ",".join(["1.0", "0.0", "0.0", "0.0", "0.0"] * 3 + ["1.0"]) + ";;"
    frames = "".join(f"  Frame B{i} {{ FrameTransformMatrix {{ {eye} }} }}\n" for i in range(bones))
    verts = ",\n".join(f"    {i * 0.01:.2f};{(i % 2) * 0.1:.1f};0.0;" for i in range(bones)) + ";"
    faces = ",\n".join(f"    3;{i},{i + 1},{i + 2};" for i in range(bones - 2)) + ";"
    normals = ",\n".join("    0.0;0.0;-1.0;" for _ in range(bones)) + ";"
    weights = "".join(f'    SkinWeights {{ "B{i}"; 1; {i}; 1.0; {eye} }}\n' for i in range(bones))
    path.write_text(f"""xof 0303txt 0032
Frame Root {{
{frames}  Mesh Strip {{
    {bones};
{verts}
    {bones - 2};
{faces}
    MeshNormals {{ {bones};
{normals}
      {bones - 2};
{faces}
    }}
    XSkinMeshHeader {{ 1; 3; {bones}; }}
{weights}  }}
}}
""")
