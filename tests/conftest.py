import os
import shutil
import tempfile

os.environ.setdefault("OMP_NUM_THREADS", "1")
# the MPI ABI the Dedalus build of scripts/setup.sh was compiled for (see operators.dedalus_form.MPI_ABI);
# set before any test imports dedalus directly
os.environ.setdefault("MPI4PY_MPIABI", "openmpi")

# ``make test`` runs ``pytest -n 2 --dist loadfile``: each file is one unit on one worker, and a worker takes
# the next file when it is nearly done with its own.  Handing the files out longest first (per-file times of a
# full ``-n 2`` run, rounded; the docs build is first: it is the longest and runs its notebooks beside the
# other worker) lets the two workers finish together instead of one starting a long file last.
HEAVIEST_FIRST = ("test_docs.py", "test_bands.py", "test_walls.py", "test_cli.py", "test_three_d.py",
                  "test_robustness.py", "test_hard_cases.py", "test_simulation.py", "test_walls_operator.py",
                  "test_dem.py", "test_wall_pair.py", "test_streamwise.py", "test_dem_band.py",
                  "test_scene_beyond.py",
                  "test_figures.py", "test_thermal_wall.py", "test_scene_plots.py", "test_benchmarks_quick.py",
                  "test_wall_bounded.py", "test_analysis.py", "test_dedalus.py", "test_closures.py",
                  "test_nonmodal.py", "test_linearization.py", "test_readme.py", "test_scene_checks.py",
                  "test_walls_streamwise.py", "test_scene_three_d.py", "test_scene_manners.py",
                  "test_properties.py", "test_li_benyahia.py", "test_families.py", "test_determinant.py",
                  "test_scene_xarray.py", "test_newcomer_manners.py", "test_reduced.py", "test_physics.py",
                  "test_bad_input.py")


_OWN_SHARE = None


def pytest_configure(config):
    # the ten quick paper figures are computed by test_figures.py and by the docs gallery (a notebook
    # kernel the docs build starts): one directory per session lets whichever runs second read the
    # other's data (scenes.figures.registry.SHARE; the workers and their subprocesses inherit it)
    global _OWN_SHARE
    if not hasattr(config, "workerinput") and "SHEARBAND_FIGURE_SHARE" not in os.environ:
        _OWN_SHARE = tempfile.mkdtemp(prefix="shearband-figures-")
        os.environ["SHEARBAND_FIGURE_SHARE"] = _OWN_SHARE
    # pytest-xdist (3.x) re-sorts the files of --dist loadfile by their number of tests unless told not to
    # (--loadscope-reorder is its default): the order above would then only break ties, and the docs build
    # (7 tests, the longest file) was handed out among the last
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


def pytest_unconfigure(config):
    if _OWN_SHARE is not None and not hasattr(config, "workerinput"):
        shutil.rmtree(_OWN_SHARE, ignore_errors=True)


def pytest_collection_modifyitems(session, config, items):
    rank = {name: i for i, name in enumerate(HEAVIEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))      # stable: order within a file kept
