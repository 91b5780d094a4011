"""The dataset's descriptors: Frictionless ``datapackage.json``, Croissant ``croissant.json`` and the card's front matter.

The three describe the stored tables, each column's type, unit and meaning, all rendered from one
description of the columns (:func:`gearlib.data.schema.table_fields`); the data package and the
Croissant metadata also give the sha256 of every file, the front matter follows the Hugging Face
convention (one config per table). A partitioned table (:data:`gearlib.data.schema.TABLE_PATHS`) is
one resource per part file in the data package, a file set (a glob of its parts) in Croissant, with
a file object per part for its sha256 and size, and a glob of its parts in the front matter.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import pyarrow as pa
import yaml

from gearlib import __version__
from gearlib.core.io import PART_GLOB, read_schema, sha256, table_files, table_rows
from gearlib.data.schema import LABEL, PRIMARY_KEYS, TABLES, Field, table_fields

KEYWORDS = ["gear", "crack", "vibration", "fault diagnosis", "simulation", "condition monitoring"]

LICENSES = {"CC-BY-4.0": ("https://creativecommons.org/licenses/by/4.0/",
                          "Creative Commons Attribution 4.0 International")}
"""URL and title of each licence the configuration allows (``dataset.license``)."""

DESCRIPTION = ("Simulated vibration of a spur pinion/gear pair (12-degree-of-freedom gear-rotor-bearing "
               "model) with a crack at the pinion's pitch circle, over crack depth, input torque and "
               "speed, on several specimens (gear pairs) of each dataset variant, with sensor noise levels. See README.md.")


def _kind(t: pa.DataType) -> str:
    """The kind of an Arrow type: ``boolean``, ``integer``, ``number``, ``list`` or ``string``."""
    for kind, test in (("boolean", pa.types.is_boolean), ("integer", pa.types.is_integer),
                       ("number", pa.types.is_floating), ("list", pa.types.is_list)):
        if test(t):
            return kind
    return "string"


# Frictionless reads a Parquet list cell as a numpy array, which its "list"/"array" types
# reject, so a list field is "any"; its description says what it holds.
_FRICTIONLESS_TYPES = {"boolean": "boolean", "integer": "integer", "number": "number", "list": "any", "string": "string"}
_CROISSANT_TYPES = {"boolean": "sc:Boolean", "integer": "sc:Integer", "number": "sc:Float", "string": "sc:Text"}


def table_schema(fields: Sequence[Field], primary_key: list[str] | None = None) -> dict[str, Any]:
    """Frictionless Table Schema of a table: each field's type, unit and description."""
    out = []
    for f in fields:
        field = {"name": f.name, "type": _FRICTIONLESS_TYPES[_kind(f.arrow_type)], "description": f.description}
        if f.unit:
            field["unit"] = f.unit
        out.append(field)
    schema: dict[str, Any] = {"fields": out}
    if primary_key:
        schema["primaryKey"] = primary_key
    return schema


def _stored_fields(paths: dict[str, Path], config: dict[str, Any]) -> dict[str, list[Field]]:
    return {name: table_fields(name, read_schema(paths[name]), config) for name in TABLES}


def _parts(path: Path) -> list[tuple[str, Path]]:
    """The files of the table at ``path`` (:func:`gearlib.core.io.table_files`), each with its path
    relative to the dataset folder (``features/variant=idealised/part-00000.parquet``)."""
    return [(f.relative_to(path.parent).as_posix(), f) for f in table_files(path)]


def _glob(path: Path) -> str:
    """The files of the table at ``path`` as a glob relative to the dataset folder."""
    return path.name if path.is_file() else f"{path.name}/{PART_GLOB}"


def datapackage(paths: dict[str, Path], config: dict[str, Any], digests: Mapping[Path, str]) -> dict[str, Any]:
    """The Frictionless Data Package descriptor, with the sha256 of every file in ``paths``.

    ``paths`` holds the tables (:data:`~gearlib.data.schema.TABLES`), ``card`` and ``croissant``. A
    partitioned table is one resource per part file, named by its path
    (``features/variant-idealised/part-00000``), each with the table's schema. ``digests`` gives
    the hex sha256 of every table file (:func:`gearlib.core.io.table_files`), hashed once by the
    caller for the card, this and :func:`croissant`; the card's and Croissant's own are computed here.
    """
    resources = []
    for name, fields in _stored_fields(paths, config).items():
        schema = table_schema(fields, PRIMARY_KEYS[name])
        for relative, path in _parts(paths[name]):
            # No "bytes": frictionless reads Parquet through pyarrow, counts no bytes and would report
            # a mismatch; the sizes are in the card and in croissant.json.
            resources.append({
                "name": relative.removesuffix(".parquet").replace("=", "-").lower(), "path": relative,
                "title": TABLES[name], "format": "parquet", "mediatype": "application/vnd.apache.parquet",
                "hash": f"sha256:{digests[path]}", "schema": schema,
            })
    for name, title, fmt, mediatype in (("card", "dataset card", "md", "text/markdown"),
                                        ("croissant", "Croissant 1.0 metadata", "json", "application/ld+json")):
        path = paths[name]
        resources.append({
            "name": name, "path": path.name, "title": title, "format": fmt, "mediatype": mediatype,
            "encoding": "utf-8", "bytes": path.stat().st_size, "hash": f"sha256:{sha256(path)}",
        })
    ds = config["dataset"]
    url, title = LICENSES[ds["license"]]
    return {
        "name": ds["name"],
        "title": ds["title"],
        "description": DESCRIPTION,
        "version": __version__,
        "licenses": [{"name": ds["license"], "path": url, "title": title}],
        "keywords": KEYWORDS,
        "sources": [{"title": f"gearlib {__version__} simulation"}],
        "resources": resources,
    }


# Croissant 1.0 (http://mlcommons.org/croissant/1.0): the JSON-LD context of the specification.
_CROISSANT_CONTEXT = {
    "@language": "en",
    "@vocab": "https://schema.org/",
    "citeAs": "cr:citeAs",
    "column": "cr:column",
    "conformsTo": "dct:conformsTo",
    "cr": "http://mlcommons.org/croissant/",
    "rai": "http://mlcommons.org/croissant/RAI/",
    "data": {"@id": "cr:data", "@type": "@json"},
    "dataType": {"@id": "cr:dataType", "@type": "@vocab"},
    "dct": "http://purl.org/dc/terms/",
    "equivalentProperty": "cr:equivalentProperty",
    "examples": {"@id": "cr:examples", "@type": "@json"},
    "extract": "cr:extract",
    "field": "cr:field",
    "fileProperty": "cr:fileProperty",
    "fileObject": "cr:fileObject",
    "fileSet": "cr:fileSet",
    "format": "cr:format",
    "includes": "cr:includes",
    "isLiveDataset": "cr:isLiveDataset",
    "jsonPath": "cr:jsonPath",
    "key": "cr:key",
    "md5": "cr:md5",
    "parentField": "cr:parentField",
    "path": "cr:path",
    "recordSet": "cr:recordSet",
    "references": "cr:references",
    "regex": "cr:regex",
    "repeated": "cr:repeated",
    "replace": "cr:replace",
    "samplingRate": "cr:samplingRate",
    "sc": "https://schema.org/",
    "separator": "cr:separator",
    "source": "cr:source",
    "subField": "cr:subField",
    "transform": "cr:transform",
}


def croissant(paths: dict[str, Path], config: dict[str, Any], digests: Mapping[Path, str]) -> dict[str, Any]:
    """Croissant 1.0 metadata of the dataset: its files with sha256, record sets and fields.

    One record set per table (:data:`~gearlib.data.schema.TABLES`), one field per column, typed from the stored
    Parquet schema; a list column (the windows' ``samples``) is a repeated field. Croissant 1.0
    has no unit property, so each field's unit ends its description in brackets. The
    classification target :data:`~gearlib.data.schema.LABEL` carries the ``cr:Label`` data type.
    Every file is a file object with its sha256 and size; a partitioned table's record set reads
    the file set of its parts (``features-files``: ``includes`` its glob), one file's its file object.
    ``digests`` gives the hex sha256 of every table file, as for :func:`datapackage`.
    """
    ds = config["dataset"]
    distribution, record_sets = [], []
    for name, fields in _stored_fields(paths, config).items():
        path = paths[name]
        for relative, part in _parts(path):
            distribution.append({
                "@type": "cr:FileObject", "@id": relative, "name": relative, "description": TABLES[name],
                "contentUrl": relative, "contentSize": f"{part.stat().st_size} B",
                "encodingFormat": "application/x-parquet", "sha256": digests[part],
            })
        source = {"fileObject": {"@id": path.name}}
        if path.is_dir():
            source = {"fileSet": {"@id": f"{name}-files"}}
            distribution.append({"@type": "cr:FileSet", "@id": f"{name}-files", "name": f"{name}-files",
                                 "description": f"{TABLES[name]}: the parts of {path.name}/",
                                 "encodingFormat": "application/x-parquet", "includes": _glob(path)})
        out = []
        for f in fields:
            repeated = pa.types.is_list(f.arrow_type)
            field = {
                "@type": "cr:Field", "@id": f"{name}/{f.name}", "name": f.name,
                "description": f.description + (f" [{f.unit}]" if f.unit else ""),
                "dataType": _CROISSANT_TYPES[_kind(f.arrow_type.value_type if repeated else f.arrow_type)],
                "source": {**source, "extract": {"column": f.name}},
            }
            if f.name == LABEL:
                field["dataType"] = [field["dataType"], "cr:Label"]
            if repeated:
                field["repeated"] = True
            out.append(field)
        record_sets.append({
            "@type": "cr:RecordSet", "@id": name, "name": name, "description": TABLES[name],
            "key": [{"@id": f"{name}/{k}"} for k in PRIMARY_KEYS[name]], "field": out,
        })
    return {
        "@context": _CROISSANT_CONTEXT,
        "@type": "sc:Dataset",
        "conformsTo": "http://mlcommons.org/croissant/1.0",
        "name": ds["name"],
        "description": DESCRIPTION,
        "license": LICENSES[ds["license"]][0],
        "url": "README.md",
        "version": __version__,
        "keywords": KEYWORDS,
        "citeAs": _citation(config),
        "distribution": distribution,
        "recordSet": record_sets,
    }


def _citation(config: dict[str, Any]) -> str:
    ds = config["dataset"]
    return (f"gearlib contributors. {ds['title']} (dataset {ds['name']}), made with gearlib "
            f"{__version__}. {ds['license']}.")


def _hf_dtype(t: pa.DataType) -> dict[str, Any]:
    """A Hugging Face ``datasets`` feature of Arrow type ``t``, as the card's YAML writes it."""
    if pa.types.is_list(t):
        return {"list": _hf_dtype(t.value_type)["dtype"]}
    if pa.types.is_large_string(t):
        return {"dtype": "large_string"}
    names = {pa.float32(): "float32", pa.float64(): "float64", pa.bool_(): "bool", pa.string(): "string"}
    return {"dtype": names.get(t, str(t))}  # integers print as int32, int64...


def _size_category(rows: int) -> str:
    """The Hugging Face size bucket of a table of ``rows`` rows (n<1K, 1K<n<10K, ...)."""
    bounds = ["1K", "10K", "100K", "1M", "10M", "100M", "1B"]
    for i, bound in enumerate(bounds):
        if rows < 10 ** (3 + i):
            return f"n<{bound}" if i == 0 else f"{bounds[i - 1]}<n<{bound}"
    return "n>1B"


def card_front_matter(paths: dict[str, Path], config: dict[str, Any]) -> str:
    """The dataset card's YAML front matter in the Hugging Face convention.

    One config per table (:data:`~gearlib.data.schema.TABLES`; ``features`` the default), each a single ``train``
    split of its Parquet file or the glob of its parts, with its features typed from the stored schema
    (``dataset_info``), the licence, task categories, tags and the size category of the
    features table.
    """
    ds = config["dataset"]
    fields = _stored_fields(paths, config)
    meta = {
        "pretty_name": ds["title"],
        "license": ds["license"].lower(),
        "task_categories": ["tabular-classification", "tabular-regression"],
        "tags": [k.replace(" ", "-") for k in KEYWORDS],
        "size_categories": [_size_category(table_rows(paths["features"]))],
        "configs": [{"config_name": name, "data_files": [{"split": "train", "path": _glob(paths[name])}],
                     **({"default": True} if name == "features" else {})} for name in TABLES],
        "dataset_info": [{"config_name": name,
                          "features": [{"name": f.name, **_hf_dtype(f.arrow_type)} for f in fields[name]]}
                         for name in TABLES],
    }
    return "---\n" + yaml.safe_dump(meta, sort_keys=False, allow_unicode=True) + "---\n\n"
