"""Helpers shared by the tests: cases, closed forms, oracles, result factories.

Imported as ``tests.support.<module>``: ``[tool.pytest.ini_options] pythonpath``
puts the repository root on the path, so no test edits ``sys.path``.
"""
