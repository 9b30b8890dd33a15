"""Runnable OpenMDAO problem scripts (importable as ``problems.<name>`` by the tests)."""
