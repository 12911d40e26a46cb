"""Seeding of the shipped demo data (idempotent: running it twice changes nothing).

What the demo consists of (``docs/formats.md``, "Demo lift"):

- vessels ``demo-sscv`` and ``demo-barge``;
- the shipped hydrodynamic datasets of ``liftcast/data/hydro`` (Capytaine NetCDF),
  stored under the names of :data:`DEMO_DATASETS`;
- the four stage models ``demo-free-floating`` … ``demo-set-down`` of
  ``liftcast/data/models`` (built by ``scripts/make_demo_models.py``), each with its
  hydrodynamic reference mapped to the stored dataset;
- the operation ``demo`` (``liftcast/data/operations/demo.json``);
- the demo forecast ``liftcast/data/forecasts/demo.json`` as sea-state set ``demo``.

Everything is matched by name: what exists is left as it is (a stored model is never
replaced, so calibrations of the demo models survive a re-seed), what is missing is
added. A stage model whose dataset file is not shipped (yet) is skipped with a warning
and added by a later seed. All of it happens in one transaction.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from liftcast.db.lookup import name_taken
from liftcast.db.models import HydroDataset, Operation, SeaStateSet, StageModel, Vessel
from liftcast.db.session import transaction
from liftcast.services.hashing import json_sha256

LOG = logging.getLogger(__name__)

DEMO_VESSELS = (
    ("demo-sscv", "Generic semi-submersible crane vessel with the thesis' main particulars"),
    ("demo-barge", "Cargo barge of the thesis' H-542 mass"),
)


@dataclass(frozen=True)
class DemoDataset:
    """A shipped hydrodynamic dataset: file in ``data/hydro``, stored name, vessel."""

    reference: str
    filename: str
    name: str
    vessel: str


#: The shipped datasets; ``reference`` is the name the stage models use.
DEMO_DATASETS: tuple[DemoDataset, ...] = (
    DemoDataset("sscv_barge_multibody", "sscv_barge_multibody.nc",
                "demo-sscv-barge-multibody", "demo-sscv"),
    DemoDataset("sscv_single", "sscv_single.nc", "demo-sscv-single", "demo-sscv"),
    DemoDataset("barge_single", "barge_single.nc", "demo-barge-single", "demo-barge"),
)
#: Stage models: (stored name, stage, file in ``data/models``).
DEMO_MODELS: tuple[tuple[str, str, str], ...] = tuple(
    (f"demo-{s}", s, f"demo-{s}.json")
    for s in ("free-floating", "lift-off", "free-hanging", "set-down")
)
DEMO_OPERATION = "demo"
DEMO_SEA_STATES = "demo"


def data_dir() -> Path:
    """The package's shipped data folder."""
    return Path(str(resources.files("liftcast") / "data"))


def _vessels(session: Session) -> tuple[dict[str, int], int]:
    existing = {v.name: v for v in session.scalars(select(Vessel))}
    added = 0
    for name, description in DEMO_VESSELS:
        if name not in existing:
            row = Vessel(name=name, description=description)
            session.add(row)
            session.flush()
            existing[name] = row
            added += 1
    return {n: v.id for n, v in existing.items()}, added


def _datasets(session: Session, data: Path, vessels: Mapping[str, int]) -> tuple[set[str], int]:
    from liftcast.services.hydro_datasets import import_hydro_dataset

    stored = set(session.scalars(select(HydroDataset.name)))
    added = 0
    for ds in DEMO_DATASETS:
        if ds.name in stored:
            continue
        path = data / "hydro" / ds.filename
        if not path.exists():
            LOG.warning("demo dataset %s is not shipped (yet): %s skipped", path, ds.name)
            continue
        import_hydro_dataset(session, name=ds.name, fmt="capytaine-nc",
                             uploads=[(ds.filename, path.read_bytes())],
                             vessel_id=vessels.get(ds.vessel))
        stored.add(ds.name)
        added += 1
    return stored, added


def _model_refs(model: Mapping[str, Any]) -> set[str]:
    return {b["hydro"]["database"] for b in model.get("bodies", []) if "hydro" in b}


def _models(session: Session, data: Path, datasets: set[str],
            vessels: Mapping[str, int]) -> int:
    from liftcast.services.stage_models import store_stage_model

    by_ref = {ds.reference: ds.name for ds in DEMO_DATASETS}
    stored = set(session.scalars(select(StageModel.name)))
    added = 0
    for name, stage, filename in DEMO_MODELS:
        if name in stored:
            continue
        model = json.loads((data / "models" / filename).read_text(encoding="utf-8"))
        refs = _model_refs(model)
        unknown = refs - set(by_ref)
        if unknown:
            raise ValueError(f"demo model {filename}: hydro references {sorted(unknown)} are "
                             f"not shipped datasets ({sorted(by_ref)})")
        hydro = {ref: by_ref[ref] for ref in refs}
        missing = sorted(set(hydro.values()) - datasets)
        if missing:
            LOG.warning("demo model %s needs datasets %s that are not stored: skipped",
                        name, missing)
            continue
        row = store_stage_model(session, name=name, model=model, stage=stage, hydro=hydro,
                                reason="shipped demo model (thesis lift, "
                                       "scripts/make_demo_models.py)")
        row.vessel_id = vessels.get("demo-sscv")
        added += 1
    return added


def demo_operation_definition(data: Path | None = None) -> tuple[str, str, dict[str, Any]]:
    """Name, description and stored ``definition`` of the shipped demo operation.

    The file is an ``OperationCreate`` document (``liftcast.api.schemas``) plus a
    ``rationale`` of each limit, which is not part of the definition; the document is
    validated with the API's schema so the stored row is what the API would store.
    """
    from liftcast.api.schemas import OperationCreate

    path = (data or data_dir()) / "operations" / "demo.json"
    doc = json.loads(path.read_text(encoding="utf-8"))
    doc.pop("rationale", None)
    op = OperationCreate.model_validate(doc)
    return op.name, op.description, op.model_dump(mode="json",
                                                  exclude={"name", "description"})


def _operation(session: Session, data: Path) -> int:
    name, description, definition = demo_operation_definition(data)
    if name_taken(session, Operation, name):
        return 0
    session.add(Operation(name=name, description=description, definition=definition,
                          sha256=json_sha256(definition)))
    session.flush()
    return 1


def _sea_states(session: Session, data: Path) -> int:
    from liftcast.services.sea_states import import_sea_states

    if name_taken(session, SeaStateSet, DEMO_SEA_STATES):
        return 0
    path = data / "forecasts" / "demo.json"
    import_sea_states(session, name=DEMO_SEA_STATES, kind="forecast", fmt="forecast-json",
                      uploads=[(path.name, path.read_bytes())])
    return 1


DEMO_RECORD = "demo"


def _record(session: Session, data: Path) -> int:
    """The shipped demo lift record (free-hanging, with a hidden effect), named ``demo``."""
    from liftcast.db.models import LiftRecordRow
    from liftcast.services.records import import_record, pack_folder

    folder = data / "records" / "demo"
    if not folder.is_dir():
        return 0
    if name_taken(session, LiftRecordRow, DEMO_RECORD):
        return 0
    import_record(session, uploads=[("demo.zip", pack_folder(folder))], name=DEMO_RECORD)
    return 1


def seed_demo(database_url: str, *, data: Path | None = None) -> dict[str, int]:
    """Insert what is missing of the demo data; return counts of rows added.

    Parameters
    ----------
    database_url : SQLAlchemy URL of a migrated database.
    data : the data folder (default: the package's ``liftcast/data``).
    """
    folder = data or data_dir()
    with transaction(database_url) as session:
        vessels, n_vessels = _vessels(session)
        datasets, n_datasets = _datasets(session, folder, vessels)
        n_models = _models(session, folder, datasets, vessels)
        n_operations = _operation(session, folder)
        n_sea_states = _sea_states(session, folder)
        n_records = _record(session, folder)
    return {"vessels_added": n_vessels, "hydro_datasets_added": n_datasets,
            "stage_models_added": n_models, "operations_added": n_operations,
            "sea_state_sets_added": n_sea_states, "records_added": n_records}
