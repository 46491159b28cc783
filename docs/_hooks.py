"""MkDocs hook: publish benchmarks/README.md (the one index of the benchmark scripts) as a page."""

from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parent.parent


def on_files(files, config):
    """Add ``benchmarks.md`` generated from ``benchmarks/README.md``."""
    text = (ROOT / "benchmarks" / "README.md").read_text()
    files.append(File.generated(config, "benchmarks.md", content=text))
    return files
