"""numba's one-time start-up, done when the compiled kernels' modules are imported.

The first time a process compiles a numba function or loads one from its cache, numba imports and
registers all its typing and lowering implementations (``numba.np.*``, ``numba.cpython.*``, ...,
``BaseContext.refresh``): a fixed cost that does not depend on which or how many kernels a run
uses. Importing this module pays it once, as part of importing the kernels (like ``import numba``
itself), so that the first call of a kernel only loads that kernel's cached machine code.
"""
try:
    from numba.core.registry import cpu_target
    _refresh = cpu_target.target_context.refresh
except (ImportError, AttributeError):     # a numba without this internal: the start-up stays lazy
    _refresh = None
if _refresh is not None:
    _refresh()
