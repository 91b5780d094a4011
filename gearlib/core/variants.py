"""Dataset variants: the sections of ``config/variants/<name>.yaml`` laid over the configuration.

:func:`variant_config` is the one reader of variant files; a variant may ``extends:`` another and
hold only what differs from it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from gearlib.core.parameters import ParameterError, merge_config, validate_config


def _default_variants_dir() -> Path:
    """The packaged variant files (wheel install) or the repository's ``config/variants``."""
    packaged = Path(__file__).with_name("variants")
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / "config" / "variants"


def variant_config(config: dict[str, Any], name: str, directory: str | Path | None = None) -> dict[str, Any]:
    """The configuration with dataset variant ``name`` laid over it.

    A variant (``config/variants/<name>.yaml``) holds only the sections that differ between the
    datasets of one run: all of its own (``purpose``, ``errors``, ``sensor``, ``baseline``, which
    ``config/config.yaml`` does not hold), and any other section it changes; the sections it
    omits are the configuration's. A variant that ``extends: <other>`` holds only what differs
    from that other variant: its sections are laid over the other's (which may extend a third).
    The result also records its name under ``variant``, and is checked against both schemas
    (:func:`validate_config`). Library functions take this merged configuration; nothing else
    reads variant files.

    Parameters
    ----------
    config : dict
        The configuration (:func:`load_config`).
    name : str
        The variant's name, the stem of its file.
    directory : str or Path, optional
        Folder of the variant files; default the repository's (or the installed package's)
        ``config/variants``.

    Returns
    -------
    dict
        A new merged configuration (``config`` is left unchanged).

    Raises
    ------
    ParameterError
        If no file of that name exists (the message lists the allowed names), it does not hold
        a mapping of sections, it extends an unknown variant or itself (through others), or the
        merged configuration breaks a schema (the message names the variant and the key).
    """
    folder = Path(directory) if directory is not None else _default_variants_dir()
    merged = {**merge_config(config, _variant_sections(folder, name, ())), "variant": name}
    try:
        validate_config(merged, variant=True)
    except ParameterError as err:
        raise ParameterError(f"variant {name!r}: {err}", name=err.name, value=err.value,
                             allowed=err.allowed) from None
    return merged


def _variant_sections(folder: Path, name: str, chain: tuple[str, ...]) -> dict[str, Any]:
    """The sections of variant ``name`` in ``folder``, those of the variant it ``extends`` beneath
    its own (``chain``: the variants that extend it, to refuse a cycle)."""
    allowed = sorted(p.stem for p in folder.glob("*.yaml"))
    if not isinstance(name, str) or name not in allowed:
        key = f"variant {chain[-1]!r}: extends" if chain else "variant"
        raise ParameterError(f"{key} = {name!r} is not one of the variants {allowed} (files in {folder})")
    if name in chain:
        raise ParameterError(f"variant {chain[0]!r} extends itself: {' -> '.join(chain + (name,))}")
    with open(folder / f"{name}.yaml") as fh:
        sections = yaml.safe_load(fh) or {}
    if not isinstance(sections, dict) or "variant" in sections:
        raise ParameterError(f"variant file {str(folder / f'{name}.yaml')!r} must hold a mapping of "
                             "sections (and no 'variant' key: the file name is the variant's name)")
    parent = sections.pop("extends", None)
    if parent is None:
        return sections
    return merge_config(_variant_sections(folder, parent, chain + (name,)), sections)
