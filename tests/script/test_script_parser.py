"""The generic syntax: tokens, properties and objects, positions, recovery."""
from __future__ import annotations

import pytest

from compositor.errors import ScriptError
from compositor.script.nodes import Obj, Prop, Source
from compositor.script.parser import parse, unquote


def nodes_of(text: str):
    r = parse(text, Source("t.material", "t.material", text))
    return r.nodes, r.errors


def words(prop: Prop) -> list[str]:
    return [prop.key.value] + [v.value for v in prop.values]


def test_property_and_object_shapes():
    nodes, errors = nodes_of("material M\n{\n  technique\n  {\n    pass { lighting off }\n  }\n}\n")
    assert errors == []
    (m,) = nodes
    assert isinstance(m, Obj) and [t.value for t in m.head] == ["material", "M"]
    (tech,) = m.children
    (ps,) = tech.children
    (prop,) = ps.children
    assert words(prop) == ["lighting", "off"]


def test_brace_after_blank_and_comment_lines_still_opens_the_object():
    nodes, errors = nodes_of("material M\n\n// a comment\n/* another */\n{\n}\n")
    assert errors == [] and isinstance(nodes[0], Obj) and nodes[0].children == []


def test_newline_ends_a_property():
    nodes, errors = nodes_of("material M {\n a 1 2\n b\n c \"x y\"\n}")
    assert errors == []
    assert [words(p) for p in nodes[0].children] == [["a", "1", "2"], ["b"], ["c", "x y"]]


def test_braces_and_colon_stand_alone_but_words_keep_slashes_and_quotes():
    nodes, errors = nodes_of('material A:B{\n tex foo//x a/b "q" c"d\n}\n')
    assert errors == []
    (m,) = nodes
    assert [t.value for t in m.head] == ["material", "A"] and [t.value for t in m.base_toks] == ["B"]
    assert words(m.children[0]) == ["tex", "foo//x", "a/b", "q", 'c"d']


def test_comments_only_at_the_start_of_a_token():
    nodes, errors = nodes_of("material M { // comment { not a brace\n a b// c\n /* x } */ d\n}\n")
    assert errors == []
    # "b//" is one word (a comment starts only a token); "/* x } */" is a comment
    assert [words(p) for p in nodes[0].children] == [["a", "b//", "c"], ["d"]]


def test_word_with_comment_marks_inside_is_one_word():
    nodes, errors = nodes_of("material M {\n a b//c d/*e\n}\n")
    assert errors == [] and words(nodes[0].children[0]) == ["a", "b//c", "d/*e"]


@pytest.mark.parametrize("raw, value", [
    ('"plain"', "plain"),
    ('"with \\"quotes\\""', 'with "quotes"'),
    ('"back\\slash"', "back\\slash"),
    ('"two\\\\"', None),            # OGRE: the backslash run escapes the quote
    ('"multi\nline"', "multi\nline"),
])
def test_quoted_strings(raw, value):
    if value is None:
        assert unquote('"a\\\\""') == 'a"'
        return
    nodes, errors = nodes_of(f"material M {{\n a {raw}\n}}\n")
    assert errors == []
    assert nodes[0].children[0].values[0].value == value


def test_variables_are_tokens_of_their_own():
    nodes, errors = nodes_of("material M {\n texture $tex\n}\n")
    assert errors == [] and nodes[0].children[0].values[0].type == "VARIABLE"


def test_positions_are_one_based_line_and_column():
    text = "\n\nmaterial M\n{\n\ttechnique {\n   pass {}\n }\n}\n"
    nodes, _ = nodes_of(text)
    m = nodes[0]
    assert (m.cls_tok.line, m.cls_tok.column) == (3, 1)
    tech = m.children[0]
    assert (tech.head[0].line, tech.head[0].column) == (5, 2)
    loc = tech.loc()
    assert loc.line_text == "\ttechnique {" and str(loc) == "t.material:5:2"


def test_crlf_and_tabs():
    nodes, errors = nodes_of("material M\r\n{\r\n\tlighting\toff\r\n}\r\n")
    assert errors == [] and words(nodes[0].children[0]) == ["lighting", "off"]


def test_empty_and_comment_only_files():
    for text in ("", "\n\n", "// only a comment", "/* block */\n// line\n"):
        nodes, errors = nodes_of(text)
        assert nodes == [] and errors == []


def test_top_level_property_without_final_newline():
    nodes, errors = nodes_of("import * from x.material")
    assert errors == [] and words(nodes[0]) == ["import", "*", "from", "x.material"]


# -- recovery ------------------------------------------------------------------

def one_error(text: str) -> ScriptError:
    nodes, errors = nodes_of(text)
    assert len(errors) == 1, [e.format() for e in errors]
    assert all(isinstance(e, ScriptError) and e.severity == "error" for e in errors)
    return errors[0]


def test_unclosed_block_names_the_object_and_its_brace_and_keeps_it():
    text = "material A\n{\n technique\n {\n  pass {}\n"
    nodes, errors = nodes_of(text)
    assert [(e.line, e.column) for e in errors] == [(2, 1), (4, 2)]
    assert errors[0].message == ("expected '}' to close 'material A' opened here, before the "
                                 "end of the file")
    assert "'technique'" in errors[1].message
    assert nodes[0].children[0].children[0].head[0].value == "pass"


def test_unmatched_closing_brace_is_dropped():
    text = "material A {}\n}\nmaterial B {}\n"
    e = one_error(text)
    assert (e.line, e.column) == (2, 1) and e.message == "unmatched '}': no block is open here"
    nodes, _ = nodes_of(text)
    assert [n.head[1].value for n in nodes] == ["A", "B"]


def test_block_without_header():
    e = one_error("{ lighting off }\nmaterial B {}\n")
    assert e.message.startswith("expected an object header") and (e.line, e.column) == (1, 1)


def test_missing_brace_after_header_with_base():
    text = "material A : B\n technique {}\n}\nmaterial C {}\n"
    e = one_error(text)
    assert e.message == "expected '{' after object header 'material A : B'"
    assert (e.line, e.column) == (1, 15)
    nodes, _ = nodes_of(text)
    assert len(nodes) == 2 and nodes[0].children[0].head[0].value == "technique"


def test_missing_base_name_after_colon():
    e = one_error("material A : {\n}\n")
    assert e.message == "expected the name of a base object after ':'" and e.column == 14


def test_colon_in_a_property_value():
    text = "material M {\n texture a:b\n lighting off\n}\n"
    e = one_error(text)
    assert "unexpected ':'" in e.message and e.line == 2
    nodes, _ = nodes_of(text)
    assert [p.key.value for p in nodes[0].children if isinstance(p, Prop)] == ["lighting"]


def test_unterminated_string_ends_at_the_line():
    text = 'material M {\n texture "abc\n lighting off\n}\n'
    e = one_error(text)
    assert e.message.startswith("unterminated string") and (e.line, e.column) == (2, 10)
    nodes, _ = nodes_of(text)
    assert [p.key.value for p in nodes[0].children] == ["texture", "lighting"]


def test_unterminated_comment_runs_to_the_end_of_file():
    nodes, errors = nodes_of("material A {}\n/* never closed\nmaterial B {}\n")
    assert [e.message for e in errors] == ["unterminated comment: '/*' has no closing '*/'"]
    assert len(nodes) == 1


def test_line_starting_with_a_variable_or_string():
    for text, what in (("material M {\n $x foo\n a b\n}\n", "variable $x"),
                       ('material M {\n "x" foo\n a b\n}\n', "a quoted string")):
        nodes, errors = nodes_of(text)
        assert [e.message for e in errors] == [
            f"expected a keyword or object class at the start of a line, got {what}"]
        assert [p.key.value for p in nodes[0].children] == ["a"]


def test_error_cascade_is_bounded():
    nodes, errors = nodes_of("}\n" * 500)
    assert len(errors) == 51 and errors[-1].message.startswith("too many errors")


def test_binary_garbage_gives_only_script_errors():
    text = bytes(range(256)).decode("latin-1") * 4
    nodes, errors = nodes_of(text)
    assert errors and all(isinstance(e, ScriptError) for e in errors)
