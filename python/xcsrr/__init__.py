# SPDX-License-Identifier: MIT
"""xcsrr: an eXtended Classifier System with real-valued inputs and real-valued actions."""

import os as _os

# Developer override: load the compiled modules from a plain CMake build directory (a
# finder ahead of the others: an editable install's own finder maps them otherwise).
if _os.environ.get("XCSRR_CORE_DIR"):
    import importlib.machinery as _machinery
    import sys as _sys

    class _CoreDir:
        folder = _os.environ["XCSRR_CORE_DIR"]

        @classmethod
        def find_spec(cls, fullname, path=None, target=None):
            if fullname in (__name__ + "._core", __name__ + "._render"):
                spec = _machinery.PathFinder.find_spec(fullname, [cls.folder])
                if spec is None:
                    # Not a fall-through to an installed copy: that would run other code
                    # than the build named.
                    raise ImportError(f"XCSRR_CORE_DIR={cls.folder!r} holds no compiled "
                                      f"{fullname} (a build with -DXCSRR_PYTHON=ON puts it there"
                                      + (", with -DXCSRR_WITH_RENDER=ON the renderer"
                                         if fullname.endswith("_render") else "")
                                      + "); unset XCSRR_CORE_DIR to use the installed one",
                                      name=fullname)
                return spec
            return None

    _sys.meta_path.insert(0, _CoreDir)
    __path__.insert(0, _CoreDir.folder)  # noqa: F821

from . import _core  # noqa: E402
from .agent import XCSRR  # noqa: E402
from .cluster import cluster_actions, linkage, threshold_profile  # noqa: E402
from .params import Params  # noqa: E402

__version__ = "0.1.0"
#: Whether the compiled core has the ODE plants and the agent-plant loop.
WITH_SIM = bool(_core.with_sim)
#: Whether the compiled core has the OSMesa renderer.
WITH_RENDER = bool(_core.with_render)
#: The file of the loaded compiled core (its bytes identify the build).
CORE_FILE: str = _core.__file__

__all__ = ["XCSRR", "Params", "linkage", "cluster_actions", "threshold_profile", "WITH_SIM",
           "WITH_RENDER", "CORE_FILE", "__version__"]

if WITH_RENDER:
    __all__ += ["render", "save_png", "snapshot"]


def __getattr__(name):
    # The renderer (OSMesa and its LLVM) loads on first use, not with the learner; so do
    # the Gymnasium environments (Gymnasium takes ~0.2 s to import).
    if WITH_RENDER and name in ("render", "save_png", "snapshot"):
        import importlib

        render = importlib.import_module(".render", __name__)
        return render if name == "render" else getattr(render, name)
    if WITH_SIM and name == "envs":
        import importlib

        return importlib.import_module(".envs", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

if WITH_SIM:
    from . import loop, sim  # noqa: E402,F401
    from ._gym import register_when_imported  # noqa: E402
    from .sim import BallScrew, BallScrewParams, DisturbanceParams, Torso, TorsoParams  # noqa: E402,F401

    __all__ += ["sim", "loop", "envs", "Torso", "BallScrew", "TorsoParams", "BallScrewParams",
                "DisturbanceParams"]
    # xcsrr/Torso-v0 and xcsrr/BallScrew-v0: registered now if Gymnasium is imported,
    # else as soon as it is (without importing it here).
    register_when_imported()
