import pytest

from sar_optical_stereo.core.errors import MetadataError
from sar_optical_stereo.core.io.xmlsafe import find_text, parse_xml, parse_xml_bytes

BILLION_LAUGHS = b"""<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">]>
<lolz>&lol2;</lolz>"""
EXTERNAL = b"""<?xml version="1.0"?><!DOCTYPE x [<!ENTITY e SYSTEM "file:///etc/passwd">]><x>&e;</x>"""


@pytest.mark.parametrize("data", [BILLION_LAUGHS, EXTERNAL])
def test_entity_declarations_are_refused(data):
    with pytest.raises(MetadataError, match="DOCTYPE or entities"):
        parse_xml_bytes(data, "evil.xml")


def test_truncated_xml_names_file_and_position(tmp_path):
    path = tmp_path / "t.xml"
    path.write_bytes(b"<a><b>1</b><c>")
    with pytest.raises(MetadataError, match=r"t.xml is not well-formed XML \(line 1"):
        parse_xml(path)


def test_namespaces_are_stripped_and_missing_elements_named():
    root = parse_xml_bytes(b'<r xmlns="urn:x"><s:a xmlns:s="urn:s">7</s:a></r>')
    assert root.tag == "r"
    assert find_text(root, "a", "f.xml") == "7"
    assert find_text(root, "b", "f.xml", required=False) is None
    with pytest.raises(MetadataError, match="f.xml: the element b/c is missing"):
        find_text(root, "b/c", "f.xml")
