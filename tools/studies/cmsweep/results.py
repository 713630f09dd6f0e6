"""DIR/results.parquet: a Parquet dataset, one file per finished point
(part-<point id>.parquet), each written to a temporary name and renamed, so a
killed sweep leaves only whole rows and every finished point is kept."""

import glob
import os

import pyarrow as pa
import pyarrow.parquet as pq

from .point import METRIC_KEYS, ROW_KEYS, SUMMARY_KEYS

_TYPES = {"string": pa.string(), "bool": pa.bool_(), "int64": pa.int64(), "float64": pa.float64()}


def input_type(axis):
    if axis.values is not None:
        vals = axis.values
    elif axis.dist["dist"] == "choice":
        vals = axis.dist["values"]
    else:
        return pa.float64()
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return pa.float64()
    return pa.string()


def schema_for(spec):
    fields = [pa.field(a.name, input_type(a)) for a in spec.axes]
    for group in (ROW_KEYS, SUMMARY_KEYS, METRIC_KEYS):
        fields += [pa.field(k, _TYPES[t]) for k, t in group.items()]
    return pa.schema(fields)


def _coerce(value, typ):
    if value is None:
        return None
    if pa.types.is_string(typ):
        return value if isinstance(value, str) else str(value)
    if pa.types.is_floating(typ):
        return float(value)
    if pa.types.is_integer(typ):
        return int(value)
    if pa.types.is_boolean(typ):
        return bool(value)
    return value


def results_dir(out_dir):
    return os.path.join(out_dir, "results.parquet")


def write_row(out_dir, schema, row):
    d = results_dir(out_dir)
    os.makedirs(d, exist_ok=True)
    cols = {f.name: [_coerce(row.get(f.name), f.type)] for f in schema}
    table = pa.Table.from_pydict(cols, schema=schema)
    final = os.path.join(d, f"part-{row['point_id']}.parquet")
    tmp = os.path.join(d, f".part-{row['point_id']}.tmp")  # dataset readers skip dot files
    pq.write_table(table, tmp)
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, final)


def done_ids(out_dir):
    return {
        os.path.basename(p)[len("part-") : -len(".parquet")]
        for p in glob.glob(os.path.join(results_dir(out_dir), "part-*.parquet"))
    }


def read(out_dir, schema=None):
    """The whole table (pyarrow.Table), rows in point order."""
    files = sorted(glob.glob(os.path.join(results_dir(out_dir), "part-*.parquet")))
    if not files:
        return pa.Table.from_pylist([], schema=schema) if schema is not None else None
    tables = [pq.read_table(f, schema=schema) if schema is not None else pq.read_table(f) for f in files]
    t = pa.concat_tables(tables)
    return t.sort_by("point_index")
