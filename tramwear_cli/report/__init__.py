"""The report: result stores in, a self-contained HTML report and a Markdown summary out.

    from tramwear_cli.report import build_report
    result = build_report(["results/flexibility"], "results/report")
    result.html_path, result.markdown_path

See docs/report.md for what each section shows and how it is computed.
"""

from tramwear_cli.report.build import DEFAULT_OUT, ReportResult, build_report
from tramwear_cli.report.study import Study, find_studies, load_study

__all__ = ["DEFAULT_OUT", "ReportResult", "Study", "build_report", "find_studies", "load_study"]
