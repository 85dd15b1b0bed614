# The package `skelgraph`: the compiled module (_core) and the Dask fan-out of tiled builds
# (skelgraph.distributed, imported on its own: it needs dask.distributed).
from ._core import *  # noqa: F401,F403
from ._core import __doc__, __version__  # noqa: F401
from . import _core

# The classes say they are skelgraph's (help(), repr, pickle find them here).
for _name in dir(_core):
    _value = getattr(_core, _name)
    if isinstance(_value, type) and _value.__module__ == __name__ + "._core":
        _value.__module__ = __name__
del _name, _value
