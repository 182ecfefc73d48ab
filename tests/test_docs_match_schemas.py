"""The format pages cannot drift from the validators: every field a JSON Schema accepts is
documented on its page, and the page's YAML examples validate against the schema."""
import json
import re

import jsonschema
import pytest
import yaml

from mhc_core.paths import REPO_ROOT

PAGES = [("fsm/schema.json", "docs/fsm.md"), ("planning/task_schema.json", "docs/planning.md")]
# What makes a YAML block on a page a whole file rather than a fragment of one.
WHOLE = {"fsm/schema.json": {"initial", "states"}, "planning/task_schema.json": {"actions", "reward"}}


def _fields(schema: dict) -> set[str]:
    out = set(schema.get("properties", {}))
    for definition in schema.get("$defs", schema.get("definitions", {})).values():
        out |= set(definition.get("properties", {}))
    return out


@pytest.mark.parametrize("schema_file, page", PAGES)
def test_every_schema_field_is_documented(schema_file, page):
    schema = json.loads((REPO_ROOT / schema_file).read_text())
    text = (REPO_ROOT / page).read_text()
    missing = sorted(f for f in _fields(schema) if not re.search(rf"\b{re.escape(f)}\b", text))
    assert not missing, f"{page} does not document {missing} (accepted by {schema_file})"


@pytest.mark.parametrize("schema_file, page", PAGES)
def test_the_pages_complete_examples_validate(schema_file, page):
    schema = json.loads((REPO_ROOT / schema_file).read_text())
    blocks = re.findall(r"```yaml\n(.*?)```", (REPO_ROOT / page).read_text(), flags=re.S)
    complete = [yaml.safe_load(b) for b in blocks]
    complete = [d for d in complete if isinstance(d, dict) and WHOLE[schema_file] <= set(d)]
    assert complete, f"{page} has no complete YAML example"
    for d in complete:
        jsonschema.validate(d, schema)
