"""What fuzzing found (tests/fuzz/), checked at the command line. The crashing inputs
themselves are replayed by fuzz_NAME_regressions from tests/fuzz/regressions/NAME/."""
from test_bad_input import assert_clean_failure, render_file


def test_obj_relative_index_of_the_most_negative_integer(run, tmp_path):
    # -9223372036854775808 made `-i` overflow (undefined behaviour), which passed the check
    # for relative indices before the first vertex; the face then failed later without a line.
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n"
    r, scene = render_file(run, tmp_path, "llong_min.obj", text)
    assert_clean_failure(r, tmp_path, f"{scene}:4", "reaches before the first vertex")


def test_ply_vertex_coordinate_of_an_integer_type(run, tmp_path):
    # CGAL's PLY reader looked a uchar x up as a float property, got a null pointer and
    # crashed (SIGSEGV); the scanner now names the property's line.
    header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty uchar x\nproperty float y\nproperty float z\n"
    body = "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    r, scene = render_file(run, tmp_path, "uchar_x.ply", header + body)
    assert_clean_failure(r, tmp_path, f"{scene}:4", "'x' must be a float or a double")


def test_ply_huge_count_of_rows_without_properties(run, tmp_path):
    # An element with no properties read its declared rows one by one, each in no time:
    # 1e14 of them ran for hours. A row now counts at least a byte against the file's size.
    header = "ply\nformat ascii 1.0\nelement junk 99999999999999\nelement vertex 3\n"
    body = ("property float x\nproperty float y\nproperty float z\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    r, scene = render_file(run, tmp_path, "empty_rows.ply", header + body)
    assert_clean_failure(r, tmp_path, f"{scene}:3", "more than the rest of the file can hold")
