from tramwear_cli.cli import app

app(prog_name="tramwear")
