"""The case-file reference documents every key the parser accepts.

Reads the serde structs of `src/case/schema.rs` as text (their field names, or a
`#[serde(rename = "...")]`) and checks that each key appears, in backticks, in its table's
section of `docs/reference/case-file.md`. A key added to the schema without documentation,
or a new table without a section, fails here.
"""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "src" / "case" / "schema.rs"
DOC = ROOT / "docs" / "reference" / "case-file.md"

# Which section of the reference documents each schema struct.
SECTIONS = {
    "CaseInput": "Top-level tables",
    "LaminateInput": "[laminate] and [laminates.NAME]",
    "LayerInput": "[[laminate.layers]]",
    "BeamInput": "[beam]",
    "SegmentInput": "[[beam.segments]]",
    "TipMassInput": "[tip_mass]",
    "MaterialInput": "[materials.NAME]",
    "ControlInput": "[control]",
    "DampingInput": "[damping]",
    "InitialInput": "[initial]",
    "SimulationInput": "[simulation]",
    "MassInput": "[[masses]]",
    "SpringInput": "[[springs]]",
}


def schema_fields():
    """{struct name: [serde key, ...]} of the structs in schema.rs."""
    text = SCHEMA.read_text()
    structs = {}
    for match in re.finditer(r"struct\s+(\w+)\s*\{(.*?)\n\}", text, re.S):
        name, body = match.group(1), match.group(2)
        keys, rename = [], None
        for line in body.splitlines():
            attribute = re.search(r'#\[serde\(.*rename\s*=\s*"([^"]+)"', line)
            if attribute:
                rename = attribute.group(1)
            field = re.match(r"\s*pub(?:\([^)]*\))?\s+(?:r#)?(\w+)\s*:", line)
            if field:
                keys.append(rename or field.group(1))
                rename = None
        structs[name] = keys
    return structs


def doc_sections():
    """{heading: text} of the reference's `## ` sections."""
    sections, heading = {}, None
    for line in DOC.read_text().splitlines():
        if line.startswith("## "):
            heading = line[3:].strip()
            sections[heading] = ""
        elif heading is not None:
            sections[heading] += line + "\n"
    return sections


def test_schema_is_parsed():
    structs = schema_fields()
    assert "BeamInput" in structs and "theory" in structs["BeamInput"]
    assert sum(len(keys) for keys in structs.values()) > 50


def test_every_schema_struct_has_a_section():
    missing = sorted(set(schema_fields()) - set(SECTIONS))
    assert not missing, f"schema structs without a section in {DOC.name}: {missing} (add them to SECTIONS and the doc)"
    sections = doc_sections()
    absent = sorted(h for h in SECTIONS.values() if h not in sections)
    assert not absent, f"sections missing from {DOC.name}: {absent}"


def test_every_schema_key_is_documented():
    sections = doc_sections()
    undocumented = []
    for struct, keys in schema_fields().items():
        text = sections.get(SECTIONS.get(struct, ""), "")
        for key in keys:
            if struct == "CaseInput":
                found = f"`[{key}" in text or f"`[[{key}" in text
            else:
                found = f"`{key}`" in text
            if not found:
                undocumented.append(f"{struct}.{key}")
    assert not undocumented, f"keys of src/case/schema.rs not documented in {DOC}: {undocumented}"


def fenced_blocks(text, language):
    return re.findall(r"```" + language + r"\n(.*?)```", text, re.S)


def test_readme_examples_are_the_quickstart_examples():
    """The README's Rust and Python snippets are, verbatim, the code of the two quick-start
    examples that the test command runs."""
    readme = (ROOT / "README.md").read_text()
    rust = (ROOT / "examples" / "00_quickstart.rs").read_text()
    rust_code = "\n".join(l for l in rust.splitlines() if not l.startswith("//!")).strip()
    assert [b.strip() for b in fenced_blocks(readme, "rust")] == [rust_code]
    python = (ROOT / "examples" / "python" / "00_quickstart.py").read_text()
    python_code = python.split('"""', 2)[2].strip()
    assert [b.strip() for b in fenced_blocks(readme, "python")] == [python_code]


def test_readme_is_short_and_links_resolve():
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 200
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md")), ROOT / "examples" / "README.md"]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", doc.read_text()):
            if "://" in target:
                continue
            assert (doc.parent / target).exists(), f"{doc.relative_to(ROOT)} links to missing {target}"
        assert "../shared" not in doc.read_text()


def test_every_cli_command_and_flag_is_documented(cli):
    """Every subcommand of `smartbeam --help` and every flag of `smartbeam CMD --help` is
    named in docs/reference/cli.md."""
    doc = (ROOT / "docs" / "reference" / "cli.md").read_text()
    top = cli("--help").stdout
    commands = re.findall(r"^  ([a-z]+)  ", top.split("Commands:")[1].split("Options:")[0], re.M)
    commands = [c for c in commands if c != "help"]
    assert len(commands) >= 8, top
    missing = []
    for command in [None, *commands]:
        if command and f"smartbeam {command}" not in doc:
            missing.append(f"command {command}")
        text = cli(*([command] if command else []), "--help").stdout
        for flag in sorted(set(re.findall(r"(?<![\w-])--[a-z][a-z-]*", text)) - {"--help", "--version"}):
            if not re.search(r"(?<![\w-])" + re.escape(flag) + r"(?![\w-])", doc):
                missing.append(f"{command or 'global'} {flag}")
    assert not missing, f"not in docs/reference/cli.md: {missing}"
