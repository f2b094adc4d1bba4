"""Write story results as JUnit XML, the format CI systems show as a test report.

One <testcase> per story (classname `stories.<file stem>`), a <failure> for a broken
expectation, an <error> for a story that could not be loaded or crashed; the transcript
goes in the element body so a CI page shows the whole conversation. Control characters
from story files or the model are written escaped (`\x1b`): XML 1.0 cannot hold most of
them, and a CI page must not render them.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Sequence

from dialog_agent.escaped_text import clean
from dialog_agent.stories.results import ERROR, FAILED, StoryResult


def junit_tree(results: Sequence[StoryResult], suite_name: str = "dialog-stories") -> ET.Element:
    failures = sum(r.status == FAILED for r in results)
    errors = sum(r.status == ERROR for r in results)
    total_time = sum(r.seconds for r in results)
    root = ET.Element("testsuites", name=suite_name, tests=str(len(results)),
                      failures=str(failures), errors=str(errors), time=f"{total_time:.3f}")
    suite = ET.SubElement(root, "testsuite", name=suite_name, tests=str(len(results)),
                          failures=str(failures), errors=str(errors), skipped="0",
                          time=f"{total_time:.3f}")
    for result in results:
        case = ET.SubElement(suite, "testcase", classname=f"stories.{clean(result.test_id)}",
                             name=clean(result.name), file=clean(result.path),
                             time=f"{result.seconds:.3f}")
        message = clean(result.message())
        if result.status == FAILED:
            element = ET.SubElement(case, "failure", message=message, type="StoryFailure")
            element.text = clean(result.transcript(), keep_newlines=True)
        elif result.status == ERROR:
            element = ET.SubElement(case, "error", message=message, type="StoryError")
            element.text = clean(result.transcript(), keep_newlines=True) or message
    return root


def write_junit(results: Sequence[StoryResult], path: str | Path,
                suite_name: str = "dialog-stories") -> Path:
    """Write the XML file (parent folders are created) and return its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tree = ET.ElementTree(junit_tree(results, suite_name))
    ET.indent(tree)
    tree.write(path, encoding="utf-8", xml_declaration=True)
    return path
