"""``tramwear report`` on a store written with the synthetic work functions: outputs, messages
and exit codes."""

from helpers.studies import FAKE, small_scenario
from typer.testing import CliRunner

from tramwear_cli.cli import app
from tramwear_cli.study.runner import execute_run
from tramwear_cli.study.store import ResultStore

runner = CliRunner()


def invoke(*args):
    result = runner.invoke(app, [str(a) for a in args])
    assert "Traceback" not in result.output, result.output
    return result


def _store(tmp_path):
    store = ResultStore(tmp_path / "results" / "small")
    execute_run(small_scenario(orders="1-8"), store, jobs=1, work_module=FAKE, command=["test"])
    return store


def test_report_writes_html_and_markdown(tmp_path):
    store = _store(tmp_path)
    out = tmp_path / "rep"
    result = invoke("report", store.root.parent, "--out", out, "--title", "Depot 3")  # a folder of stores
    assert result.exit_code == 0, result.output
    assert f"report of small: {out / 'report.html'} and {out / 'report.md'} (1 figure)" in result.output  # issue 14 point 13
    assert "<title>Depot 3</title>" in (out / "report.html").read_text()
    assert (out / "report.md").read_text().startswith("# Depot 3\n")
    assert (out / "figures" / "small_etc.png").is_file()


def test_report_user_errors_exit_2(tmp_path):
    store = _store(tmp_path)
    result = invoke("report", tmp_path / "nothing-here")
    assert result.exit_code == 2 and "no such folder" in result.output
    result = invoke("report", store.root, "--out", tmp_path / "rep", "--compare", "small")
    assert result.exit_code == 2 and "--compare small: give at least two scenario names" in result.output
    result = invoke("report", store.root, "--out", tmp_path / "rep", "--compare", "small,radius")
    assert result.exit_code == 2 and "no loaded store holds scenario radius" in result.output


def test_report_figures_have_print_resolution(tmp_path):
    """Issue 14 point 4: 300 dpi, i.e. a page-wide (7 in) figure of at least 2000 px."""
    import struct

    store = _store(tmp_path)
    out = tmp_path / "rep"
    invoke("report", store.root, "--out", out)
    png = (out / "figures" / "small_etc.png").read_bytes()
    width, height = struct.unpack(">II", png[16:24])
    assert width >= 2000, (width, height)
