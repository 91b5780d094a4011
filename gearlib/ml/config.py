"""The benchmark's configuration: the ``benchmark`` section and its ``detection`` subsection, validated.

It holds the names the benchmark's tables and documents use (metrics, the primary metric per
task, the non-deterministic time columns, the detector families, their training protocols,
folds and feature sets), the experiments of the classifier benchmark (:class:`Experiment`,
:class:`BenchmarkConfig`), the detection benchmark's settings (:class:`DetectionConfig`), the
fault-type benchmark's (:class:`FaultConfig`) and the cross-speed protocol's (:class:`SpeedShiftConfig`).
Task and model names are those of :mod:`gearlib.ml.models`, which builds the models; the
hyperparameter grids are checked against the pipelines it builds. The settings' defaults are
``config/config.yaml``'s ``benchmark`` section, their one place: a partial section is laid over it
(:meth:`BenchmarkConfig.from_dict`, :meth:`DetectionConfig.from_dict`).
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from typing import Any, Sequence

from gearlib.core.parameters import ParameterError, load_config
from gearlib.ml import pod
from gearlib.ml.models import MODELS, ONE_CLASS, SPECTRUM_MODELS, TASKS, build_model
from gearlib.ml.protocols import PROTOCOLS
from gearlib.signals.features import BASELINE_FEATURE_NAMES, FEATURE_NAMES
from gearlib.signals.indices import TIME_DOMAIN_UNITS

TIME_COLUMNS = ("fit_time_s", "predict_time_s")
"""The only non-deterministic columns of the scores table."""
CLASSIFICATION_METRICS = ("accuracy", "balanced_accuracy", "f1_macro", "roc_auc")
"""``roc_auc`` is scored for detection only (of the decision function, or the cracked-class
probability), NaN for severity."""
REGRESSION_METRICS = ("mae_mm", "r2")
PRIMARY_METRIC = {"detection": "balanced_accuracy", "severity": "balanced_accuracy", "regression": "mae_mm"}

SUPERVISED = ("linear", "knn", "svm_rbf", "random_forest", "hist_gb", "spectrum_linear", "minirocket")
"""Supervised detectors (models of :mod:`gearlib.ml.models`; ``spectrum_linear`` on the order spectra of
the raw windows, ``minirocket`` on the raw windows, the others on the feature table)."""
WINDOW_MODELS = ("minirocket",)
"""Supervised detectors on the raw windows."""
BASELINES = ("global", "condition")
PROTOCOL = {"threshold": "healthy_only", **{m: "healthy_only" for m in ONE_CLASS},
            **{m: "group_by_run" for m in SUPERVISED}}
"""Training protocol of each detector family."""
FOLDS = ("group_by_run", "leave_one_specimen_out")
"""Outer folds of the detection benchmark (:func:`gearlib.ml.protocols.outer_splits`)."""
FEATURE_SETS = ("standard", "specimen_baseline")
"""``standard``: the features of the window alone; ``specimen_baseline``: the healthy-only
detectors on the baseline-relative indicators (``baseline_indicators``, of
:data:`gearlib.signals.features.BASELINE_FEATURE_NAMES`) in place of ``indicators``, the classifiers on
the window's features and the baseline-relative ones."""
SETTINGS = ("seed", "outer_folds", "inner_folds", "spectrum_orders")
"""The ``benchmark`` keys a section that omits them takes from ``config/config.yaml``. The other
keys say what runs, and a section that omits them runs none of it: no experiments (refused), no
grids (no search), no saved models, no ``classifier_variant`` (a dataset of one variant only)."""
EXPERIMENT_DEFAULTS = {"channel_sets": ("all",), "noise_levels": "clean"}
"""The keys an experiment given by a Python caller may omit: every channel, at the clean level.
``config/config.yaml`` has no default experiment (the schema requires both keys in each of its
experiments, and a list replaces the default's whole), so these are no repeat of its values."""


def default_section() -> dict[str, Any]:
    """The ``benchmark`` section of the default configuration (``config/config.yaml``)."""
    return load_config()["benchmark"]


# ---------------------------------------------------------------------------------------------
# The classifier benchmark
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Experiment:
    """One block of the benchmark: every combination of its lists is evaluated.

    ``noise_levels`` is ``"clean"`` (train and test at the cleanest ``noise_level``) or ``"all"`` (train
    and test at each level in turn); the ``train_clean_test_noisy`` protocol always trains at the
    clean level and tests at every level. ``channel_sets`` entries are ``"all"`` (every channel),
    ``"each"`` (every channel on its own) or a channel name.
    """

    name: str
    tasks: tuple[str, ...]
    models: tuple[str, ...]
    protocols: tuple[str, ...]
    channel_sets: tuple[str, ...]
    noise_levels: str


@dataclass(frozen=True)
class BenchmarkConfig:
    """The ``benchmark`` section of the config (see ``config/config.yaml`` for each key)."""

    seed: int
    outer_folds: int
    inner_folds: int
    spectrum_orders: int
    grids: dict
    experiments: tuple[Experiment, ...]
    save_models: dict
    detection: dict
    """The ``detection`` subsection, validated by :class:`DetectionConfig`."""
    averaging: dict
    """The ``averaging`` subsection: what the detection benchmark per revolutions averaged changes of
    ``detection`` (:func:`gearlib.ml.averaging.averaging_config`)."""
    classifier_variant: str
    """The dataset variant the classifier experiments and saved models use (:func:`classifier_variant_of`)."""
    faults: dict
    """The ``faults`` subsection: the fault-type benchmark, validated by :class:`FaultConfig`."""
    speed_shift: dict
    """The ``speed_shift`` subsection: the cross-speed protocol, validated by :class:`SpeedShiftConfig`."""

    @classmethod
    def from_dict(cls, section: dict) -> "BenchmarkConfig":
        """Validate the ``benchmark`` config section and build the config.

        The :data:`SETTINGS` the section omits are those of :func:`default_section`; its
        ``detection`` subsection is laid over the default's by :meth:`DetectionConfig.from_dict`.
        """
        section = {**{k: v for k, v in default_section().items() if k in SETTINGS}, **section}
        experiments = []
        for raw in section.pop("experiments", []):
            raw = dict(raw)
            missing = [k for k in ("name", "tasks", "models", "protocols") if k not in raw]
            if missing:
                raise ParameterError(f"benchmark experiment {raw.get('name', '?')!r} lacks keys {missing}")
            exp = Experiment(
                name=str(raw.pop("name")),
                tasks=tuple(raw.pop("tasks")),
                models=tuple(raw.pop("models")),
                protocols=tuple(raw.pop("protocols")),
                channel_sets=tuple(raw.pop("channel_sets", EXPERIMENT_DEFAULTS["channel_sets"])),
                noise_levels=str(raw.pop("noise_levels", EXPERIMENT_DEFAULTS["noise_levels"])),
            )
            if raw:
                raise ParameterError(f"benchmark experiment {exp.name!r}: unknown keys {sorted(raw)}")
            _check_names(f"experiment {exp.name!r} tasks", exp.tasks, TASKS)
            _check_names(f"experiment {exp.name!r} models", exp.models, MODELS)
            _check_names(f"experiment {exp.name!r} protocols", exp.protocols, PROTOCOLS)
            if exp.noise_levels not in ("clean", "all"):
                raise ParameterError(f"benchmark experiment {exp.name!r}: noise_levels must be 'clean' or 'all', "
                                     f"got {exp.noise_levels!r}")
            experiments.append(exp)
        cfg = cls(
            seed=int(section.pop("seed")),
            outer_folds=int(section.pop("outer_folds")),
            inner_folds=int(section.pop("inner_folds")),
            spectrum_orders=int(section.pop("spectrum_orders")),
            grids=dict(section.pop("grids", {})),
            experiments=tuple(experiments),
            save_models=dict(section.pop("save_models", {})),
            detection=dict(section.pop("detection", None) or {}),
            averaging=dict(section.pop("averaging", None) or {}),
            classifier_variant=str(section.pop("classifier_variant", "")),
            faults=dict(section.pop("faults", None) or {}),
            speed_shift=dict(section.pop("speed_shift", None) or {}),
        )
        if section:
            raise ParameterError(f"benchmark: unknown keys {sorted(section)}")
        if not cfg.experiments:
            raise ParameterError("benchmark experiments: at least one experiment is needed")
        if cfg.outer_folds < 2 or cfg.inner_folds < 2:
            raise ParameterError("benchmark outer_folds and inner_folds must be >= 2")
        if cfg.spectrum_orders < 1:
            raise ParameterError(f"benchmark spectrum_orders must be >= 1, got {cfg.spectrum_orders}")
        _check_grids(cfg.grids, "grids")
        _check_names("save_models tasks", tuple(cfg.save_models.get("tasks", ())), TASKS)
        _check_names("save_models models", tuple(cfg.save_models.get("models", ())), MODELS)
        return cfg


def classifier_variant_of(cfg: BenchmarkConfig, variants: Sequence[str]) -> str:
    """The variant the classifier experiments run on: ``benchmark.classifier_variant``, or the
    only variant of a dataset built with one."""
    variants = list(variants)
    if len(variants) == 1:
        return variants[0]
    if cfg.classifier_variant not in variants:
        raise ParameterError(f"benchmark.classifier_variant = {cfg.classifier_variant!r} must be one of the "
                             f"dataset's variants {variants}")
    return cfg.classifier_variant


def _check_grids(grids: dict, where: str) -> None:
    """Refuse a hyperparameter grid (``benchmark.<where>``) of an unknown kind, model or pipeline parameter."""
    for kind in grids:
        if kind not in ("classification", "regression"):
            raise ParameterError(f"benchmark {where}: keys must be 'classification' or 'regression', got {kind!r}")
        _check_names(f"{where}.{kind}", tuple(grids[kind]), MODELS)
        task = "regression" if kind == "regression" else "detection"
        for model, grid in grids[kind].items():
            known = build_model(model, task, 0).get_params()
            bad = [k for k in (grid or {}) if k not in known]
            if bad:
                raise ParameterError(f"benchmark {where}.{kind}.{model}: unknown parameters {bad}; the "
                                     f"pipeline has {sorted(k for k in known if '__' in k)}")


def _check_names(what: str, names: Sequence[str], allowed: Sequence[str]) -> None:
    bad = [n for n in names if n not in allowed]
    if bad:
        raise ParameterError(f"benchmark {what}: {bad} not in the allowed {tuple(allowed)}")


def _section(name: str, section: dict | None, cls: type) -> dict:
    """The ``benchmark.<name>`` section with the keys it omits (``None``: every key) taken from the default
    configuration's (:func:`default_section`); a key that is not a field of the dataclass ``cls`` is refused."""
    section = dict(section or {})
    known = set(cls.__dataclass_fields__)
    bad = sorted(set(section) - known)
    if bad:
        raise ParameterError(f"benchmark.{name}: unknown keys {bad}; allowed {sorted(known)}")
    return {**default_section()[name], **section}


def _name_lists(name: str, section: dict, allowed: dict[str, tuple[str, ...]]) -> dict[str, tuple[str, ...]]:
    """The lists of names of ``section`` (``benchmark.<name>``) that ``allowed`` keys, as tuples: each must hold
    at least one name, every one of ``allowed[key]``."""
    names = {key: tuple(section[key]) for key in allowed}
    for key, options in allowed.items():
        if not names[key]:
            raise ParameterError(f"benchmark.{name}.{key}: at least one is needed, of {options}")
        _check_names(f"{name}.{key}", names[key], options)
    return names


def _laid_detection(name: str, stage: str, detection: dict | None, section: dict,
                    feature_names: Sequence[str]) -> "DetectionConfig":
    """``benchmark.detection`` (``detection``) with the ``detection`` keys of ``section`` (``benchmark.<name>``)
    laid over it; a supervised model of the order spectra or raw windows, which ``stage`` does not compute, is
    refused."""
    try:
        det = DetectionConfig.from_dict({**(detection or {}), **(section["detection"] or {})}, feature_names)
    except ParameterError as err:
        raise ParameterError(f"benchmark.{name}.detection (laid over benchmark.detection): {err}") from None
    raw = [m for m in det.supervised if m in (*SPECTRUM_MODELS, *WINDOW_MODELS)]
    if raw:
        raise ParameterError(f"benchmark.{name}.detection.supervised: {raw} need the order spectra or raw windows, "
                             f"which {stage} does not compute; allowed: "
                             f"{[m for m in SUPERVISED if m not in (*SPECTRUM_MODELS, *WINDOW_MODELS)]}")
    return det


# ---------------------------------------------------------------------------------------------
# The detection benchmark
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DetectionConfig:
    """The ``benchmark.detection`` section of the config (see ``config/config.yaml``)."""

    false_alarm_rates: tuple[float, ...]
    indicators: tuple[str, ...]
    one_class: tuple[str, ...]
    one_class_channel_sets: tuple[str, ...]
    supervised: tuple[str, ...]
    baselines: tuple[str, ...]
    pod_link: str
    pod_scale: str
    reference: tuple[str, str]
    minirocket_kernels: int
    folds: tuple[str, ...]
    feature_sets: tuple[str, ...]
    baseline_indicators: tuple[str, ...]
    baselines_with_specimen: tuple[str, ...]

    @classmethod
    def from_dict(cls, section: dict | None, feature_names: Sequence[str]) -> "DetectionConfig":
        """Validate the section against the dataset's feature names.

        The keys it omits (``None``: every key) are those of the default configuration's
        ``benchmark.detection`` (:func:`default_section`).
        """
        section = _section("detection", section, cls)
        cfg = cls(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in section.items()})
        for what, names, allowed in (("indicators", cfg.indicators, tuple(feature_names)),
                                     ("one_class", cfg.one_class, ONE_CLASS),
                                     ("supervised", cfg.supervised, SUPERVISED),
                                     ("baselines", cfg.baselines, BASELINES),
                                     ("folds", cfg.folds, FOLDS),
                                     ("feature_sets", cfg.feature_sets, FEATURE_SETS),
                                     ("baseline_indicators", cfg.baseline_indicators, BASELINE_FEATURE_NAMES),
                                     ("baselines_with_specimen", cfg.baselines_with_specimen, cfg.baselines)):
            wrong = [n for n in names if n not in allowed]
            if wrong:
                raise ParameterError(f"benchmark.detection.{what}: {wrong} not in the allowed {allowed}")
        if not cfg.indicators:
            raise ParameterError("benchmark.detection.indicators: at least one indicator is needed")
        if not cfg.folds or not cfg.feature_sets:
            raise ParameterError("benchmark.detection: folds and feature_sets need at least one value each")
        if not cfg.false_alarm_rates or any(not 0.0 < a < 0.5 for a in cfg.false_alarm_rates):
            raise ParameterError(f"benchmark.detection.false_alarm_rates must lie in (0, 0.5), "
                                 f"got {list(cfg.false_alarm_rates)}")
        if len(cfg.reference) != 2 or cfg.reference[0] not in cfg.indicators:
            raise ParameterError(f"benchmark.detection.reference must be [indicator, channel] with the indicator "
                                 f"in indicators, got {list(cfg.reference)}")
        if "minirocket" in cfg.supervised and importlib.util.find_spec("aeon") is None:
            raise ParameterError("benchmark.detection.supervised lists minirocket, which needs aeon: "
                                 'pip install -e ".[timeseries]"')
        if not 84 <= cfg.minirocket_kernels <= 100000:
            raise ParameterError(f"benchmark.detection.minirocket_kernels must lie in [84, 100000] (84 "
                                 f"kernels a dilation), got {cfg.minirocket_kernels}")
        if cfg.pod_link not in pod.LINKS or cfg.pod_scale not in pod.SCALES:
            raise ParameterError(f"benchmark.detection: pod_link must be one of {pod.LINKS}, pod_scale one "
                                 f"of {pod.SCALES}")
        return cfg


# ---------------------------------------------------------------------------------------------
# The fault-type benchmark
# ---------------------------------------------------------------------------------------------

FAULT_MODELS = tuple(m for m in MODELS if m not in SPECTRUM_MODELS)
"""Models of the fault-type benchmark: those of the indicator table (the order spectra of the
tooth faults' raw windows are not computed)."""


@dataclass(frozen=True)
class FaultConfig:
    """The ``benchmark.faults`` section of the config (see ``config/config.yaml``): the fault-type
    benchmark of :mod:`gearlib.ml.fault_types`."""

    models: tuple[str, ...]
    """Fault-type classifiers and, in their regression form, the severity regressors."""
    protocols: tuple[str, ...]
    """Outer protocols of the fault-type classification."""
    severity_protocols: tuple[str, ...]
    """Outer protocols of the severity regression per fault type."""
    detection_noise_levels: str
    """``"clean"`` (detection per fault type at the cleanest noise level) or ``"all"`` (at each)."""
    grids: dict
    """The hyperparameter grids of the fault-type benchmark's models, in place of ``benchmark.grids``."""
    detection: DetectionConfig
    """``benchmark.detection`` with the section's ``detection`` keys laid over it."""

    @classmethod
    def from_dict(cls, section: dict | None, detection: dict | None,
                  feature_names: Sequence[str]) -> "FaultConfig":
        """Validate the section; the keys it omits are those of the default configuration's
        ``benchmark.faults`` (:func:`default_section`), and its ``detection`` keys replace those of
        ``detection`` (the ``benchmark.detection`` section)."""
        section = _section("faults", section, cls)
        names = _name_lists("faults", section, {"models": FAULT_MODELS, "protocols": PROTOCOLS,
                                                "severity_protocols": PROTOCOLS})
        levels = section["detection_noise_levels"]
        if levels not in ("clean", "all"):
            raise ParameterError(f"benchmark.faults.detection_noise_levels must be 'clean' or 'all', got {levels!r}")
        grids = dict(section["grids"] or {})
        _check_grids(grids, "faults.grids")
        det = _laid_detection("faults", "the fault-type benchmark", detection, section, feature_names)
        return cls(detection=det, detection_noise_levels=levels, grids=grids, **names)


# ---------------------------------------------------------------------------------------------
# The cross-speed protocol
# ---------------------------------------------------------------------------------------------

DIRECTIONS = {"constant_to_profile": ("constant", "profile"), "profile_to_constant": ("profile", "constant")}
"""The cross-speed protocol's directions: (train domain, test domain). ``constant``: the rows of the
constant-speed grid points; ``profile``: those of the speed-profile points, every profile pooled."""
FEATURE_GROUPS = {
    "time_domain": tuple(TIME_DOMAIN_UNITS),
    "order_tracked": tuple(n for n in FEATURE_NAMES if n not in TIME_DOMAIN_UNITS),
}
"""The features each feature group may hold (:data:`gearlib.signals.features.FEATURE_NAMES` split as
:func:`gearlib.signals.features.analyse_average` computes them): ``time_domain`` the statistics of the
raw window (:mod:`gearlib.signals.indices`), ``order_tracked`` those of its time-synchronous average
(under a varying speed resampled from the tacho pulses), its spectral lines (``mesh_amplitude``,
``ser``) included: the feature table has no spectral feature of the raw window to make a third group of."""
SPEED_SHIFT_TASKS = ("severity", "fault_type")
"""The classifiers of the cross-speed protocol: the crack depth (on the healthy and pitch-crack rows)
and the fault type (on every row, where the dataset has tooth faults)."""


@dataclass(frozen=True)
class SpeedShiftConfig:
    """The ``benchmark.speed_shift`` section of the config (see ``config/config.yaml``): the cross-speed
    protocol of :mod:`gearlib.ml.speed_shift`."""

    directions: tuple[str, ...]
    """Of :data:`DIRECTIONS`."""
    feature_groups: dict[str, tuple[str, ...]]
    """Feature group (of :data:`FEATURE_GROUPS`) -> its features: the detectors' indicators and the
    classifiers' inputs."""
    tasks: tuple[str, ...]
    """Of :data:`SPEED_SHIFT_TASKS`."""
    models: tuple[str, ...]
    """Classifiers (of :data:`FAULT_MODELS`: the indicator table, no order spectra)."""
    grids: dict
    """Their hyperparameter grids, in place of ``benchmark.grids``."""
    detection: DetectionConfig
    """``benchmark.detection`` with the section's ``detection`` keys laid over it."""

    @classmethod
    def from_dict(cls, section: dict | None, detection: dict | None,
                  feature_names: Sequence[str]) -> "SpeedShiftConfig":
        """Validate the section; the keys it omits are those of the default configuration's
        ``benchmark.speed_shift`` (:func:`default_section`), and its ``detection`` keys replace those of
        ``detection`` (the ``benchmark.detection`` section)."""
        section = _section("speed_shift", section, cls)
        names = _name_lists("speed_shift", section, {"directions": tuple(DIRECTIONS), "tasks": SPEED_SHIFT_TASKS,
                                                     "models": FAULT_MODELS})
        groups = dict(section["feature_groups"] or {})
        _check_names("speed_shift.feature_groups", tuple(groups), tuple(FEATURE_GROUPS))
        if not groups:
            raise ParameterError(f"benchmark.speed_shift.feature_groups: at least one is needed, of "
                                 f"{tuple(FEATURE_GROUPS)}")
        for group, features in groups.items():
            allowed = FEATURE_GROUPS[group]  # the table's are checked when it is read
            if not features:
                raise ParameterError(f"benchmark.speed_shift.feature_groups.{group}: at least one feature is "
                                     f"needed, of {allowed}")
            _check_names(f"speed_shift.feature_groups.{group}", tuple(features), allowed)
        grids = dict(section["grids"] or {})
        _check_grids(grids, "speed_shift.grids")
        det = _laid_detection("speed_shift", "the cross-speed protocol", detection, section, feature_names)
        if det.folds != ("leave_one_specimen_out",) or det.feature_sets != ("standard",):
            raise ParameterError("benchmark.speed_shift.detection: folds must be [leave_one_specimen_out] (a held-out "
                                 "specimen tested in both domains) and feature_sets [standard], got "
                                 f"{list(det.folds)} and {list(det.feature_sets)}")
        return cls(feature_groups={g: tuple(f) for g, f in groups.items()}, grids=grids, detection=det, **names)
