"""Scene outputs: JSON, CSV and PNG, each written atomically (see ``_io``)."""
from .._io import (atomic_write_bytes, atomic_write_text, atomic_write_with, save_figure, write_csv,  # noqa: F401
                   write_json, _jsonable)
