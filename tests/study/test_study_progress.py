"""Progress: a rich bar on a terminal, plain lines otherwise (issue 2)."""

import io

from tramwear_cli.study.progress import PlainProgress, RichProgress, make_progress


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


def test_plain_lines_when_not_a_terminal():
    stream = io.StringIO()
    progress = make_progress(stream)
    assert isinstance(progress, PlainProgress)
    progress.phase("running units", 2)
    progress.advance("case c order 1", "ok")
    progress.advance("case c order 2", "failed", "loss of contact\ntraceback...")
    progress.close()
    lines = stream.getvalue().splitlines()
    assert lines[0] == "running units: 2"
    assert lines[1].startswith("[1/2] case c order 1: ok (failed 0,")
    assert lines[2].startswith("[2/2] case c order 2: failed: loss of contact (failed 1,")
    assert "eta" in lines[1]


def test_rich_bar_on_a_terminal():
    stream = FakeTerminal()
    progress = make_progress(stream)
    assert isinstance(progress, RichProgress)
    progress.phase("running units", 3)
    progress.advance("case c order 1", "ok")
    progress.advance("case c order 2", "failed", "loss of contact [x]")
    progress.close()
    out = stream.getvalue()
    assert "running units" in out and "case c order 2: failed: loss of contact [x]" in out
    assert "2/3" in out and "failed 1" in out and "eta" in out
