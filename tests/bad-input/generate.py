#!/usr/bin/env python3
"""Write the bad-input corpus of tests/bad_input.rs.

    python3 tests/bad-input/generate.py      # rewrites valid/, mesh/, dict/, field/ next to it

Every case is one thing wrong with otherwise valid input (valid/ is the unbroken mesh):

* mesh/<case>/constant/polyMesh/  a two-cell hex mesh (12 points, 11 faces, 1 internal face,
  patches bottom/top/walls) with one file broken; read with read_poly_mesh_dir and with
  `granfoam check-mesh -case mesh/<case>`;
* dict/<case>                    one broken dictionary file, read with read_file;
* field/<case>/                  the valid mesh and a wrong 0/p, read with read_vol_field.

The expected file, line and message of each case are in tests/bad_input.rs (tables MESH,
DICT and FIELD); the
ASCII files are written one element per line after a 10-line header, so element i of the
list of a polyMesh file is on line 13 + i (the count on line 11, '(' on line 12).
"""

import gzip
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

POINTS = [
    (0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
    (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
    (0, 0, 2), (1, 0, 2), (1, 1, 2), (0, 1, 2),
]
FACES = [
    (4, 5, 6, 7),  # 0 internal, cell 0 -> cell 1
    (0, 3, 2, 1),  # 1 bottom (cell 0)
    (8, 9, 10, 11),  # 2 top (cell 1)
    (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7),  # 3-6 walls of cell 0
    (4, 5, 9, 8), (5, 6, 10, 9), (6, 7, 11, 10), (7, 4, 8, 11),  # 7-10 walls of cell 1
]
OWNER = [0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 1]
NEIGHBOUR = [1]
PATCHES = [("bottom", "patch", 1, 1), ("top", "patch", 1, 2), ("walls", "wall", 8, 3)]

CLASS = {
    "points": "vectorField",
    "faces": "faceList",
    "owner": "labelList",
    "neighbour": "labelList",
    "boundary": "polyBoundaryMesh",
    "cellZones": "regIOobject",
}


def header(obj, cls=None, fmt="ascii", arch=None, extra=""):
    """The 10-line header: FoamFile { ... } on lines 1-8, rule on 9, blank on 10."""
    cls = cls or CLASS[obj]
    fields = f"    version     2.0;\n    format      {fmt};\n"
    if arch is not None:
        fields += f'    arch        "{arch}";\n'
    fields += f"    class       {cls};\n"
    if arch is None:
        fields += '    location    "constant/polyMesh";\n'
    fields += f"    object      {obj};\n"
    return (
        "FoamFile\n{\n" + fields + extra + "}\n"
        "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n"
    )


END = "\n\n// ************************************************************************* //\n"


def ascii_list(obj, elems, count=None, cls=None):
    n = len(elems) if count is None else count
    return header(obj, cls) + f"{n}\n(\n" + "".join(e + "\n" for e in elems) + ")\n" + END


def fmt_point(p):
    return "(" + " ".join(str(x) for x in p) + ")"


def fmt_face(f):
    return f"{len(f)}(" + " ".join(str(x) for x in f) + ")"


def boundary_text(patches=PATCHES, count=None, body_override=None):
    n = len(patches) if count is None else count
    s = header("boundary") + f"{n}\n(\n"
    if body_override is not None:
        s += body_override
    else:
        for name, typ, nf, sf in patches:
            s += f"    {name}\n    {{\n        type            {typ};\n"
            s += f"        nFaces          {nf};\n        startFace       {sf};\n    }}\n"
    return s + ")\n" + END


def base_files():
    return {
        "points": ascii_list("points", [fmt_point(p) for p in POINTS]),
        "faces": ascii_list("faces", [fmt_face(f) for f in FACES]),
        "owner": ascii_list("owner", [str(o) for o in OWNER]),
        "neighbour": ascii_list("neighbour", [str(n) for n in NEIGHBOUR]),
        "boundary": boundary_text(),
    }


BIN_ARCH = "LSB;label=32;scalar=64"


def binary_list(obj, payload, count, cls=None, arch=BIN_ARCH):
    h = header(obj, cls, fmt="binary", arch=arch).encode()
    return h + f"{count}\n(".encode() + payload + b")\n" + END.encode()


def points_bytes():
    return b"".join(struct.pack("<3d", *p) for p in POINTS)


def labels_bytes(v, size=4):
    return b"".join(struct.pack("<i" if size == 4 else "<q", x) for x in v)


MESH_CASES = {}


def mesh_case(name):
    def deco(f):
        MESH_CASES[name] = f
        return f

    return deco


def lines_of(text):
    return text.split("\n")


# ---- syntax and counts in list files --------------------------------------------------------


@mesh_case("points_truncated_list")
def _(files):
    # the file ends after element 5 (line 18): no ')' closes the list opened on line 12
    files["points"] = header("points") + "12\n(\n" + "".join(fmt_point(p) + "\n" for p in POINTS[:6])


@mesh_case("points_truncated_mid_element")
def _(files):
    # cut inside element 6, "(1 1" on line 19
    files["points"] = header("points") + "12\n(\n" + "".join(fmt_point(p) + "\n" for p in POINTS[:6]) + "(1 1"


@mesh_case("points_extra_close_paren")
def _(files):
    # list closes on line 25, a second ')' on line 26
    files["points"] = files["points"].replace("\n)\n", "\n)\n)\n", 1)


@mesh_case("points_count_too_small")
def _(files):
    files["points"] = ascii_list("points", [fmt_point(p) for p in POINTS], count=11)


@mesh_case("points_count_too_large")
def _(files):
    files["points"] = ascii_list("points", [fmt_point(p) for p in POINTS], count=13)


@mesh_case("points_wrong_width")
def _(files):
    e = [fmt_point(p) for p in POINTS]
    e[3] = "(0 1)"  # line 16
    files["points"] = ascii_list("points", e)


@mesh_case("points_empty_file")
def _(files):
    files["points"] = ""


@mesh_case("owner_header_only")
def _(files):
    files["owner"] = header("owner")  # lines 1-10


@mesh_case("points_nul_bytes")
def _(files):
    # a file zero-filled after a crash: NULs from line 11 on
    files["points"] = header("points").encode() + b"\0" * 300


@mesh_case("owner_absurd_count_ascii")
def _(files):
    files["owner"] = ascii_list("owner", [str(o) for o in OWNER], count=1000000000000)


@mesh_case("owner_uniform_absurd_count")
def _(files):
    # N{value} is legal and cheap to parse; expanding it must not allocate 4 TB
    files["owner"] = header("owner") + "1000000000000{0}\n" + END


@mesh_case("owner_negative_count")
def _(files):
    files["owner"] = ascii_list("owner", [str(o) for o in OWNER], count=-11)


@mesh_case("owner_label_overflow")
def _(files):
    e = [str(o) for o in OWNER]
    e[4] = "99999999999999999999"  # line 17
    files["owner"] = ascii_list("owner", e)


@mesh_case("boundary_count_too_large")
def _(files):
    files["boundary"] = boundary_text(count=4)


# ---- binary and gzip ------------------------------------------------------------------------


@mesh_case("points_binary_absurd_count")
def _(files):
    files["points"] = binary_list("points", points_bytes(), 1000000000000)


@mesh_case("faces_binary_absurd_count")
def _(files):
    off = [4 * i for i in range(len(FACES) + 1)]
    pts = [p for f in FACES for p in f]
    h = header("faces", "faceCompactList", fmt="binary", arch=BIN_ARCH).encode()
    files["faces"] = (
        h + b"1000000000000\n(" + labels_bytes(off) + b")\n\n"
        + f"{len(pts)}\n(".encode() + labels_bytes(pts) + b")\n" + END.encode()
    )


@mesh_case("points_binary_truncated")
def _(files):
    b = binary_list("points", points_bytes(), 12)
    files["points"] = b[: len(header("points", fmt="binary", arch=BIN_ARCH)) + 4 + 200]


@mesh_case("owner_binary_wrong_label_size")
def _(files):
    # 32-bit labels under a header that says label=64: needs 88 bytes, 44 + tail remain
    files["owner"] = binary_list("owner", labels_bytes(OWNER), 11, arch="LSB;label=64;scalar=64")


@mesh_case("neighbour_binary_wrong_label_size")
def _(files):
    # one 32-bit label read as 64 bits: 8 bytes are there, but no ')' after them
    files["neighbour"] = binary_list("neighbour", labels_bytes(NEIGHBOUR), 1, arch="LSB;label=64;scalar=64")


@mesh_case("points_binary_unsupported_arch")
def _(files):
    files["points"] = binary_list("points", points_bytes(), 12, arch="LSB;label=32;scalar=16")


@mesh_case("points_binary_big_endian")
def _(files):
    files["points"] = binary_list("points", points_bytes(), 12, arch="MSB;label=32;scalar=64")


@mesh_case("points_binary_data_ascii_header")
def _(files):
    b = binary_list("points", points_bytes(), 12)
    files["points"] = b.replace(b"format      binary;", b"format      ascii;", 1)


@mesh_case("points_gz_truncated")
def _(files):
    z = gzip.compress(files.pop("points").encode(), mtime=0)
    files["points.gz"] = z[: len(z) // 2]


@mesh_case("points_gz_corrupt")
def _(files):
    z = bytearray(gzip.compress(files.pop("points").encode(), mtime=0))
    for k in range(20, 40):
        z[k] ^= 0x5A
    files["points.gz"] = bytes(z)


# ---- topology -------------------------------------------------------------------------------


@mesh_case("faces_point_out_of_range")
def _(files):
    f = [fmt_face(x) for x in FACES]
    f[4] = "4(1 2 12 5)"  # line 17
    files["faces"] = ascii_list("faces", f)


@mesh_case("faces_two_points")
def _(files):
    f = [fmt_face(x) for x in FACES]
    f[3] = "2(0 1)"  # line 16
    files["faces"] = ascii_list("faces", f)


@mesh_case("faces_negative_point")
def _(files):
    f = [fmt_face(x) for x in FACES]
    f[6] = "4(3 -1 4 7)"  # line 19
    files["faces"] = ascii_list("faces", f)


@mesh_case("faces_compact_offsets_mismatch")
def _(files):
    off = [4 * i for i in range(len(FACES) + 1)]
    off[-1] = 43  # line 13 + 11 = 24
    pts = [p for f in FACES for p in f]
    files["faces"] = (
        header("faces", "faceCompactList") + f"{len(off)}\n(\n" + "".join(f"{x}\n" for x in off)
        + ")\n\n" + f"{len(pts)}\n(\n" + "".join(f"{x}\n" for x in pts) + ")\n" + END
    )


@mesh_case("owner_length_mismatch")
def _(files):
    files["owner"] = ascii_list("owner", [str(o) for o in OWNER[:10]])


@mesh_case("owner_negative_label")
def _(files):
    e = [str(o) for o in OWNER]
    e[5] = "-1"  # line 18
    files["owner"] = ascii_list("owner", e)


@mesh_case("owner_cell_numbering_gap")
def _(files):
    # cell 1 renumbered 2: cell 1 has no faces
    e = [str(2 if o == 1 else o) for o in OWNER]
    files["owner"] = ascii_list("owner", e)
    files["neighbour"] = ascii_list("neighbour", ["2"])


@mesh_case("owner_huge_cell_label")
def _(files):
    # a cell label of 4e9 (fits a 32-bit unsigned label): no 16 GB per-cell array for it
    e = [str(o) for o in OWNER]
    e[7] = "4000000000"  # line 20
    files["owner"] = ascii_list("owner", e)


@mesh_case("neighbour_not_greater_than_owner")
def _(files):
    files["neighbour"] = ascii_list("neighbour", ["0"])  # line 13


@mesh_case("neighbour_longer_than_faces")
def _(files):
    files["neighbour"] = ascii_list("neighbour", [str(1 + i) for i in range(12)])


@mesh_case("open_cell")
def _(files):
    # cell 1 loses its top face: the reader accepts it, check-mesh must fail
    faces = FACES[:2] + FACES[3:]
    files["faces"] = ascii_list("faces", [fmt_face(f) for f in faces])
    files["owner"] = ascii_list("owner", [str(o) for o in OWNER[:2] + OWNER[3:]])
    files["boundary"] = boundary_text([("bottom", "patch", 1, 1), ("walls", "wall", 8, 2)])


# ---- boundary -------------------------------------------------------------------------------
# boundary: patch k's name on line 13 + 6k, '{' 14 + 6k, type 15 + 6k, nFaces 16 + 6k,
# startFace 17 + 6k, '}' 18 + 6k; bottom k=0, top k=1, walls k=2.


@mesh_case("boundary_patches_not_contiguous")
def _(files):
    files["boundary"] = boundary_text([("bottom", "patch", 1, 1), ("top", "patch", 1, 3), ("walls", "wall", 8, 3)])


@mesh_case("boundary_patch_past_faces")
def _(files):
    files["boundary"] = boundary_text([("bottom", "patch", 1, 1), ("top", "patch", 1, 2), ("walls", "wall", 9, 3)])


@mesh_case("boundary_missing")
def _(files):
    del files["boundary"]


@mesh_case("boundary_patch_missing_type")
def _(files):
    files["boundary"] = boundary_text().replace("        type            patch;\n", "", 2).replace(
        "    bottom\n    {\n", "    bottom\n    {\n        type            patch;\n", 1
    )


@mesh_case("boundary_missing_semicolon")
def _(files):
    # top's startFace (line 23) has no ';' before the '}' on line 24
    t = boundary_text()
    i = t.index("startFace       2;")
    files["boundary"] = t[:i] + "startFace       2" + t[i + len("startFace       2;"):]


@mesh_case("boundary_unclosed_brace")
def _(files):
    # walls' '}' (line 30) is missing: the list's ')' moves up to line 30, inside walls' dictionary
    t = boundary_text()
    i = t.rindex("    }\n")
    files["boundary"] = t[:i] + t[i + 6:]


@mesh_case("boundary_extra_close_brace")
def _(files):
    # a second '}' after top's (line 25)
    t = boundary_text()
    files["boundary"] = t.replace("startFace       2;\n    }\n", "startFace       2;\n    }\n    }\n", 1)


@mesh_case("boundary_unknown_directive")
def _(files):
    t = boundary_text()
    files["boundary"] = t.replace("        type            wall;\n", "        #frobnicate yes;\n        type            wall;\n", 1)


@mesh_case("boundary_non_utf8")
def _(files):
    # Latin-1 'a-umlaut' in top's type (line 21)
    t = boundary_text().encode()
    files["boundary"] = t.replace(b"type            patch;\n        nFaces          1;\n        startFace       2;",
                                  b"type            p\xe4tch;\n        nFaces          1;\n        startFace       2;", 1)


@mesh_case("boundary_include_missing")
def _(files):
    t = boundary_text()
    files["boundary"] = t.replace("        type            wall;\n", '        #include "wallDefaults"\n        type            wall;\n', 1)


@mesh_case("cellzones_label_out_of_range")
def _(files):
    files["cellZones"] = (
        header("cellZones") + "1\n(\n    lower\n    {\n        type            cellZone;\n"
        "        cellLabels      List<label> 2(0 5);\n    }\n)\n" + END
    )


# ---- dictionaries ---------------------------------------------------------------------------

DICT_HEADER = (
    "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
    "    object      test;\n}\n"
)  # lines 1-7; content starts on line 8

DICT_CASES = {
    # the string opened on line 8 never closes
    "unterminated_string": 'a "abc;\nb 2;\nc 3;\n',
    "unterminated_comment": "a 1;\n/* a comment\nb 2;\n",
    "unterminated_verbatim": "a 1;\ncode #{\n    int x = 1;\n",
    # b's value '2' on line 9 is not followed by ';'
    "missing_semicolon_eof": "a 1;\nb 2\n",
    # c's value on line 11, '}' on line 12
    "missing_semicolon_before_brace": "a 1;\nsub\n{\n    c 3\n}\n",
    "unclosed_brace": "a 1;\nsub\n{\n    c 3;\n",
    "extra_close_brace": "a 1;\n}\nb 2;\n",
    # '(' on line 9, ';' on line 10
    "unclosed_paren": "a 1;\nb (1 2\n  3;\nc 4;\n",
    "extra_close_paren": "a 1;\nb (1 2));\n",
    "list_count_too_small": "a List<scalar> 2(1 2 3);\n",
    "list_count_too_large": "a 1;\nb List<label> 4(1 2 3);\n",
    "list_negative_count": "a List<label> -2(1 2);\n",
    "list_absurd_count": "a 1;\nb List<scalar> 1000000000000(1 2);\n",
    "uniform_list_unclosed": "a List<scalar> 3{1.5;\n",
    "unclosed_dimensions": "a 1;\nnu [0 2 -1 0 0 0 0 0.01;\n",
    "calc_refused": 'a 1;\nb #calc "$a + 1";\n',
    "calc_at_keyword_refused": 'a 1;\n#calc "$a + 1"\n',
    "codestream_refused": "a 1;\nb #codeStream\n{\n    code #{ os << 1; #};\n};\n",
    "eval_syntax_error": "a 1;\nb #eval{ 2 * (1 + };\n",
    "eval_unclosed": "a 1;\nb #eval{ 2 * (1 + 1);\nc 3;\n",
    "eval_deep_nesting": "a 1;\nb #eval{ " + "(" * 50000 + "1" + ")" * 50000 + " };\n",
    "eval_deep_signs": "a 1;\nb #eval{ " + "-" * 100000 + "1 };\n",
    "eval_at_keyword_position": "a 1;\n#eval{ 1 + 1 }\n",
    "unknown_directive": "a 1;\n#frobnicate b;\n",
    "directive_in_value": "a 1;\nb #include \"x\";\n",
    "include_missing": 'a 1;\n#include "doesNotExist"\n',
    "include_no_name": "a 1;\n#include ;\n",
    # includes itself: refused at depth 32, on its own line 9
    "include_recursive": 'a 1;\n#include "include_recursive"\n',
    # a includes b includes a
    "include_mutual_a": 'a 1;\n#include "include_mutual_b"\n',
    "include_mutual_b": 'b 1;\n\n#include "include_mutual_a"\n',
    "undefined_variable": "a 1;\nb $granfoamUndefinedVariable;\n",
    "variable_at_keyword_is_value": "a 1;\n$a;\n",
    "variable_deep_nesting": "a 1;\nb $" + "{$" * 50000 + "a" + "}" * 50000 + ";\n",
    "inputmode_error_duplicate": "#inputMode error\na 1;\nb 2;\na 3;\n",
    "inputmode_unknown": "#inputMode sometimes\na 1;\n",
    "non_utf8_keyword": b"a 1;\nk\xe9y 2;\n",
    "non_utf8_value": b"a 1;\nb caf\xe9;\n",
    "nul_bytes": b"a 1;\nb 2;\n\0\0\0\0c 3;\n",
    "list_at_keyword_position": "a 1;\nsub\n{\n    (1 2 3);\n}\n",
    "deep_nesting_paren": "a 1;\nb " + "(" * 100000 + "\n",
    "deep_nesting_brace": "a 1;\nb " + "{c" * 50000 + "\n",
    "deep_nesting_square": "a 1;\nb " + "[" * 100000 + "\n",
    "deep_nesting_mixed": "a 1;\nb " + "([" * 50000 + "\n",
}

# files whose header itself is wrong (no DICT_HEADER in front)
RAW_DICT_CASES = {
    "header_unknown_format": "FoamFile\n{\n    version 2.0;\n    format binery;\n    class dictionary;\n}\na 1;\n",
}


def field_header(cls, obj):
    return (
        "FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
        f"    class       {cls};\n    object      {obj};\n}}\n"
    )


FIELD_CASES = {
    # volScalarField whose internalField holds vectors (line 11)
    "scalar_field_with_vectors": field_header("volScalarField", "p")
    + "\ndimensions      [0 2 -2 0 0 0 0];\n\ninternalField   nonuniform List<vector> 2((1 0 0) (0 1 0));\n\n"
    "boundaryField\n{\n    bottom { type zeroGradient; }\n    top { type zeroGradient; }\n"
    "    walls { type zeroGradient; }\n}\n",
    # two cells, three values (line 11)
    "scalar_field_wrong_size": field_header("volScalarField", "p")
    + "\ndimensions      [0 2 -2 0 0 0 0];\n\ninternalField   nonuniform List<scalar> 3(1 2 3);\n\n"
    "boundaryField\n{\n    bottom { type zeroGradient; }\n    top { type zeroGradient; }\n"
    "    walls { type zeroGradient; }\n}\n",
    # patch 'walls' has no entry in boundaryField (its '{' is on line 14)
    "field_missing_patch": field_header("volScalarField", "p")
    + "\ndimensions      [0 2 -2 0 0 0 0];\n\ninternalField   uniform 0;\n\n"
    "boundaryField\n{\n    bottom { type zeroGradient; }\n    top { type zeroGradient; }\n}\n",
    # N{v} claiming 10^12 cells (line 11): refused before it is expanded
    "scalar_field_uniform_absurd_count": field_header("volScalarField", "p")
    + "\ndimensions      [0 2 -2 0 0 0 0];\n\ninternalField   nonuniform List<scalar> 1000000000000{0};\n\n"
    "boundaryField\n{\n    \".*\" { type zeroGradient; }\n}\n",
    # unknown class name
    "field_unknown_class": field_header("volBananaField", "p")
    + "\ndimensions      [0 2 -2 0 0 0 0];\n\ninternalField   uniform 0;\n\n"
    "boundaryField\n{\n    \".*\" { type zeroGradient; }\n}\n",
}


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def main():
    for sub in ("mesh", "dict", "field", "valid"):
        shutil.rmtree(os.path.join(HERE, sub), ignore_errors=True)
    for fname, data in base_files().items():  # the unbroken mesh, a control
        write(os.path.join(HERE, "valid", "constant", "polyMesh", fname), data)
    for name, f in MESH_CASES.items():
        files = base_files()
        f(files)
        for fname, data in files.items():
            write(os.path.join(HERE, "mesh", name, "constant", "polyMesh", fname), data)
    for name, text in DICT_CASES.items():
        body = text if isinstance(text, bytes) else text.encode()
        write(os.path.join(HERE, "dict", name), DICT_HEADER.encode() + body)
    for name, text in RAW_DICT_CASES.items():
        write(os.path.join(HERE, "dict", name), text)
    for name, text in FIELD_CASES.items():
        files = base_files()
        for fname, data in files.items():
            write(os.path.join(HERE, "field", name, "constant", "polyMesh", fname), data)
        write(os.path.join(HERE, "field", name, "0", "p"), text)
    print(f"{len(MESH_CASES)} mesh cases, {len(DICT_CASES) + len(RAW_DICT_CASES)} dictionary cases, "
          f"{len(FIELD_CASES)} field cases")


if __name__ == "__main__":
    main()
