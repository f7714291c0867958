"""The shipped benchmark suites (package data): one folder per suite with its suite.toml, the
bench experiments it runs and their maps and scenes. `navfw suite list` names them; the
machinery that runs them is navfw.bench.suite."""
