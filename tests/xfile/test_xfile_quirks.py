"""The separator and syntax styles real exporters write, each as a small inline file."""
from __future__ import annotations

import numpy as np
import pytest
from xframe.xfile import XFileWarning, load, read_tree
from xframe.xfile.tree import Guid

H = b"xof 0303txt 0032\n"

QUAD = b"""Mesh quad {
 4;
 0.0;0.0;0.0;, 1.0;0.0;0.0;, 1.0;1.0;0.0;, 0.0;1.0;0.0;;
 1;
 4;0,1,2,3;;
}
"""


def mesh_of(text: bytes):
    (mesh,) = load(text).meshes
    return mesh


def test_plain_quad_fans_into_two_triangles():
    mesh = mesh_of(H + QUAD)
    assert mesh.positions.tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    assert mesh.face_sizes.tolist() == [4] and mesh.face_indices.tolist() == [0, 1, 2, 3]
    assert mesh.triangles.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert mesh.triangle_faces.tolist() == [0, 0]


def test_no_whitespace_at_all():
    text = (H + b"Frame F{FrameTransformMatrix{1,0,0,0,0,1,0,0,0,0,1,0,2,3,4,1;;}"
            b"Mesh M{4;0;0;0;,1;0;0;,1;1;0;,0;1;0;;1;4;0,1,2,3;;}}"
            b"AnimationSet S{Animation A{{F}AnimationKey{0;2;0;4;1,0,0,0;;,29;4;0,0,1,0;;;}}}")
    xf = load(text)
    assert xf.frames[0].matrix[3].tolist() == [2, 3, 4, 1]
    assert xf.meshes[0].triangles.tolist() == [[0, 1, 2], [0, 2, 3]]
    key = xf.animation_sets[0].animations[0].keys[0]
    assert key.kind == "rotation" and key.times.tolist() == [0, 29]
    assert key.values.tolist() == [[1, 0, 0, 0], [0, 0, 1, 0]]
    assert xf.animation_sets[0].animations[0].target == "F"
    assert xf.animation_sets[0].duration_ticks == 29


def test_allman_braces_crlf_and_comments():
    text = (H + b"// a comment\r\n# another one\r\nFrame Root\r\n{\r\n  Mesh quad\r\n  {\r\n"
            b"    4; // four vertices\r\n    0;0;0;,1;0;0;,   # trailing\r\n 1;1;0;,0;1;0;;\r\n"
            b"    1;\r\n    4;0,1,2,3;;\r\n  }\r\n}\r\n")
    xf = load(text)
    assert xf.frames[0].name == "Root" and len(xf.frames[0].meshes[0].positions) == 4
    assert xf.meshes[0].frame == "Root"


def test_braces_glued_to_names_and_double_and_triple_closers():
    text = H + b"""Frame Root{Frame Child{}}
AnimTicksPerSecond{30;}
AnimationSet Walk{
 Animation{
  {Child}
  AnimationKey{
   2;
   2;
   0;3;1.0,2.0,3.0;;,
   10;3;4.0,5.0,6.0;;;
  }
  AnimationOptions{1;0;}
 }
}
"""
    xf = load(text)
    assert [f.name for f, _ in xf.walk_frames()] == ["Root", "Child"]
    anim = xf.animation_sets[0].animations[0]
    assert anim.keys[0].kind == "position" and anim.keys[0].values[1].tolist() == [4, 5, 6]
    assert anim.options.open and not anim.options.linear_positions
    assert xf.animation_sets[0].ticks_per_second == 30
    assert xf.animation_sets[0].ticks_per_second_source == "file"


def test_latin1_strings_survive():
    text = H + "Material caf\xe9 { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; TextureFilename { \"b\xe9b\xe9.png\"; } }".encode(
        "latin-1")
    with pytest.warns(XFileWarning, match="b\xe9b\xe9.png"):
        xf = load(text)
    assert xf.materials[0].name == "caf\xe9"
    assert xf.textures[0].name == "b\xe9b\xe9.png"


@pytest.mark.parametrize("ref", [b"{ mat }", b"{mat}", b"{ mat <01234567-89AB-CDEF-0123-456789ABCDEF> }",
                                 b"{ <01234567-89ab-cdef-0123-456789abcdef> }"])
def test_material_given_by_reference_resolves_to_the_top_level_object(ref):
    text = (H + b"Material mat { <01234567-89AB-CDEF-0123-456789ABCDEF> 1;0;0;1;; 5; 0;0;0;; 0;0;0;; }\n"
            + QUAD.replace(b"}\n", b" MeshMaterialList { 1; 1; 0;; " + ref + b" }\n}\n"))
    xf = load(text)
    (material,) = xf.meshes[0].materials
    assert material is xf.materials[0]
    assert material.name == "mat" and material.diffuse.tolist() == [1, 0, 0, 1] and material.power == 5


def test_unknown_templates_and_objects_are_kept():
    text = H + b"""template Thing { <11111111-2222-3333-4444-555555555555> DWORD n; array FLOAT v[n]; STRING s; }
Thing t1 { 3; 1.5, 2.5, 3.5; "hello"; }
Mystery m { 1; 2; 3; "text"; <AAAAAAAA-BBBB-CCCC-DDDD-EEEEEEEEEEEE> Child { 4; } { t1 } 5.5; }
"""
    xf = load(text)
    assert xf.templates["Thing"].members[1].dims == ("n",)
    thing, mystery = xf.objects
    assert thing.values["n"] == 3 and thing.values["v"].tolist() == [1.5, 2.5, 3.5]
    assert thing.values["s"] == "hello"
    assert mystery.template is None
    data = mystery.data
    assert data[0].tolist() == [1, 2, 3] and data[1] == "text" and isinstance(data[2], Guid)
    assert data[3].tolist() == [5.5]
    assert mystery.children[0].type == "Child" and mystery.references[0].name == "t1"
    assert xf.unknown_objects == {"Thing": 1, "Mystery": 1, "Child": 1}


def test_file_declared_templates_override_and_complete_the_standard_ones():
    # heli.x style: declares AnimationKey but not TimedFloatKeys; lower-case 'float', and
    # an old Boolean declared as WORD
    text = H + b"""template AnimationKey { <10DD46A8-775B-11cf-8F52-0040333594A3>
 DWORD keyType; DWORD nKeys; array TimedFloatKeys keys[nKeys]; }
template Boolean { <4885AE61-78E8-11CF-8F52-0040333594A3> WORD truefalse; }
template Pair { <4885AE61-78E8-11CF-8F52-0040333594A4> array float v[2]; Boolean b; }
Pair { 1.5; 2.5; 1; }
Frame F {}
AnimationSet { Animation { { F } AnimationKey { 1; 1; 0; 3; 1, 1, 1;;; } } }
"""
    xf = load(text)
    assert xf.objects[0].values["v"].dtype == np.float32
    assert xf.objects[0].values["b"].dtype == np.uint16
    assert xf.animation_sets[0].animations[0].keys[0].kind == "scale"


def test_texture_file_name_spelling_and_names_with_dashes_and_digits():
    text = (H + b"Frame 01_-_Default { Mesh mesh-guard { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;"
            b" MeshMaterialList { 1; 1; 0;; Material { 1;1;1;1;; 0; 0;0;0;; 0;0;0;;"
            b" TextureFileName { \"x.png\"; } } } } }")
    with pytest.warns(XFileWarning, match="x.png"):
        xf = load(text, base_dir="/nonexistent")
    assert xf.frames[0].name == "01_-_Default" and xf.meshes[0].name == "mesh-guard"
    assert xf.materials[0].texture.name == "x.png"


def test_a_number_run_that_ends_where_a_name_starts():
    text = H + b"Header{1;0;1;}EffectInstance{\"a.fx\";EffectParamDWord{\"n\";3;}}"
    tree = read_tree(text)
    assert tree.objects[0].values == {"major": 1, "minor": 0, "flags": 1}
    assert tree.objects[1].children[0].values == {"ParamName": "n", "Value": 3}


def test_face_material_indices_shorter_than_faces():
    text = H + QUAD.replace(b"1;\n 4;0,1,2,3;;", b"2;\n 4;0,1,2,3;, 3;0,1,2;;").replace(
        b"}\n", b" MeshMaterialList { 1; 1; 0;; Material { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; } }\n}\n")
    mesh = mesh_of(text)  # one index for every face: the common shorthand
    assert mesh.material_ids.tolist() == [0, 0]


def test_binary_64_bit_floats_and_a_text_64_bit_file():
    from xframe.xfile.write_binary import write_binary

    text = b"xof 0302txt 0064\n" + QUAD.replace(b"0.0;1.0;0.0;;", b"0.1;1.0;0.0;;")
    xf = load(text)
    assert xf.meshes[0].positions.dtype == np.float32  # vertex data is float32 for the GPU
    assert xf.objects[0].values["vertices"].dtype == np.float64  # the tree keeps the file's
    binary = load(write_binary(xf))
    assert binary.header.format == "bin" and binary.header.float_bits == 64
    assert binary.objects[0].values["vertices"].tolist() == xf.objects[0].values["vertices"].tolist()


def test_mixed_polygons_take_the_per_record_path():
    text = H + b"""Mesh m { 5; 0;0;0;, 1;0;0;, 1;1;0;, 0;1;0;, 2;2;0;;
 3; 4;0,1,2,3;, 3;1,4,2;, 5;0,1,4,2,3;;
 MeshNormals { 1; 0;0;1;; 3; 4;0,0,0,0;, 3;0,0,0;, 5;0,0,0,0,0;; } }"""
    mesh = mesh_of(text)
    assert mesh.face_sizes.tolist() == [4, 3, 5]
    assert mesh.face_indices.tolist() == [0, 1, 2, 3, 1, 4, 2, 0, 1, 4, 2, 3]
    assert len(mesh.triangles) == 2 + 1 + 3
    assert mesh.triangles[3:].tolist() == [[0, 1, 4], [0, 4, 2], [0, 2, 3]]
    assert mesh.normal_indices.tolist() == [0] * 12


def test_exponents_and_odd_number_forms():
    text = H + b"Header { 1; 2; 3; } Material { 1e0;.5;-.25;+1.;; 1.5E+2; 0;0;0;; 0;0;0;; }"
    material = load(text).materials[0]
    assert material.diffuse.tolist() == [1, 0.5, -0.25, 1] and material.power == 150


def test_effect_instance_parameters():
    text = H + b"""Material glass { 1;1;1;1;; 0; 0;0;0;; 0;0;0;;
 EffectInstance { "Distorters.fx";
  EffectParamString { "DisplacementMap"; "PrivacyGlass.png"; }
  EffectParamFloats { "Tint"; 3; 0.5, 0.25, 1.0; }
  EffectParamDWord { "Passes"; 2; }
  EffectDWord { 7; }
 }
}"""
    effect = load(text).materials[0].effect
    assert effect.filename == "Distorters.fx"
    assert effect.params["DisplacementMap"] == "PrivacyGlass.png"
    assert effect.params["Tint"].tolist() == [0.5, 0.25, 1.0] and effect.params["Passes"] == 2
    assert effect.params["#3"] == 7  # the old templates carry no name: by position


def test_fvf_and_decl_data_decode_per_vertex_attributes():
    uv = np.array([[0, 0], [1, 0], [0, 1]], np.float32).view(np.uint32).reshape(-1)
    color = [0xFF102030] * 3  # D3DCOLOR ARGB
    fvf = b" FVFData { 256; 6; " + ",".join(map(str, uv)).encode() + b";; }\n"
    decl = (b" DeclData { 1; 4;0;10;0;; 3; " + ",".join(map(str, color)).encode() + b";; }\n")
    text = H + b"Mesh m { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;\n" + fvf + decl + b"}"
    mesh = load(text).meshes[0]
    assert mesh.attributes["fvf.texcoord0"].tolist() == uv.view(np.float32).reshape(3, 2).tolist()
    assert np.allclose(mesh.attributes["color0"][0], [0x10 / 255, 0x20 / 255, 0x30 / 255, 1])
    assert [(e.type, e.usage) for e in mesh.vertex_elements] == [(4, 10)]


def test_animation_target_by_guid_and_mesh_instanced_by_reference():
    text = H + b"""Mesh shared { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; }
Frame A { <AAAAAAAA-0000-0000-0000-000000000001> { shared } }
Frame B { { shared } }
AnimationSet { Animation { { <AAAAAAAA-0000-0000-0000-000000000001> } AnimationKey { 1; 1; 0;3;2,2,2;;; } } }
"""
    xf = load(text)
    (mesh,) = xf.meshes
    assert xf.frames[0].meshes == [mesh] and xf.frames[1].meshes == [mesh]
    assert xf.animation_sets[0].animations[0].target == "A"


def test_a_template_declared_after_objects_of_its_type_applies_from_there_on():
    tree = read_tree(b"xof 0303txt 0032\nPoint a { 1; 2; }\n"
                     b"template Point { <11111111-2222-3333-4444-555555555555> DWORD x; DWORD y; }\n"
                     b"Point b { 3; 4; }\n")
    first, second = tree.objects
    assert first.template is None and [p.tolist() for p in first.data] == [[1.0, 2.0]]
    assert second.template is not None and second.values == {"x": 3, "y": 4}
