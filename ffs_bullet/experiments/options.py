"""Shared option handling for the commands that run trials (run, record, batch, tune)."""

from __future__ import annotations

import argparse
from dataclasses import replace

from ..controllers import controller_class, controller_names
from ..controllers.params import build, load_params_file, parse_overrides
from ..errors import InputError
from ..localization import DEFAULT_MODE, MODES, LocalizationConfig, check_mode
from ..sim.scene import SimConfig
from .trial import RADIO_ENGINES, TrialSettings


def default_controller() -> str:
    """The default controller: ``ffs``, the paper's algorithm and the testbed's subject (``bayes`` is
    the strongest searcher shipped); the oracle where FFS is not installed."""
    return "ffs" if "ffs" in controller_names() else "oracle"


def add_trial_options(parser: argparse.ArgumentParser) -> None:
    """Options every trial-running command shares."""
    parser.add_argument("--params", metavar="FILE",
                        help="YAML file of controller parameters: a mapping NAME: VALUE, or a section per controller "
                             "(CONTROLLER: {NAME: VALUE}), or the best_params.yaml that tune writes (default: the "
                             "controllers' own defaults)")
    parser.add_argument("--param", action="append", metavar="[CONTROLLER.]NAME=VALUE",
                        help="set one parameter, of the named controller or of every one that has it; repeatable, "
                             "applied after --params (names, defaults, ranges: ffs-bullet controllers NAME)")
    parser.add_argument("--survey", metavar="FILE",
                        help="drive the RSS from a survey CSV instead of the model (default: the model)")
    parser.add_argument("--radio", metavar="FILE", help="YAML file of radio-model settings (default: the model's own)")
    add_radio_engine_options(parser)
    parser.add_argument("--faults", metavar="FILE", help="YAML file of faults to inject (default: none)")
    parser.add_argument("--fault", action="append", metavar="NAME=VALUE", help="set one fault (repeatable)")
    parser.add_argument("--physics-hz", type=int, help=f"physics rate (Hz, default {SimConfig.physics_hz})")
    parser.add_argument("--control-hz", type=int, help=f"control rate (Hz, default {SimConfig.control_hz})")
    add_localization_option(parser)


def add_radio_engine_options(parser: argparse.ArgumentParser) -> None:
    """``--radio-engine`` and ``--sionna``: which propagation engine gives the received power."""
    parser.add_argument("--radio-engine", default="image", metavar="|".join(RADIO_ENGINES),
                        help="propagation engine: the image-method model, or a map ray-traced by Sionna RT (the rt "
                             "extra; computed once per world and source, then cached; default image)")
    parser.add_argument("--sionna", metavar="FILE",
                        help="YAML file of the sionna engine's settings: solver map|paths, cell_m, samples, max_depth, "
                             "... (default: its own; docs/radio.md)")


def radio_engine_settings(args) -> dict:
    """The TrialSettings fields of ``--radio-engine`` and ``--sionna`` (checked, nothing traced)."""
    engine = getattr(args, "radio_engine", None) or "image"
    if engine not in RADIO_ENGINES:
        raise InputError(f"unknown radio engine '{engine}'; expected one of {', '.join(RADIO_ENGINES)}",
                         key="--radio-engine")
    sionna_file = getattr(args, "sionna", None)
    if sionna_file and engine != "sionna":
        raise InputError("engine settings for the sionna engine: add --radio-engine sionna", key="--sionna")
    if engine == "image":
        return {}
    if getattr(args, "survey", None):
        raise InputError("a survey replaces the radio engine: give --survey or --radio-engine, not both",
                         key="--radio-engine")
    from ..config import load_yaml
    from ..radio.sionna.config import SionnaConfig
    from ..radio.sionna.runtime import import_sionna

    cfg = SionnaConfig.from_mapping(load_yaml(sionna_file), source=sionna_file) if sionna_file else SionnaConfig()
    import_sionna()  # a missing extra or library is named now, before any work
    return {"radio_engine": engine, "sionna": cfg}


def prepare_radio(settings: TrialSettings, plan, sources, progress: bool = True) -> None:
    """Compute (or load from the cache) the fields of ``sources`` in ``plan`` that ``settings``'s
    radio engine gives, once, before trials start (a traced map takes seconds; trials then load it)."""
    if settings.radio_engine == "image" or settings.survey:
        return
    from ..radio import RadioConfig
    from ..radio.engines import radio_field

    for name in sources:
        radio_field(plan, plan.source(name), settings.radio or RadioConfig(), settings.radio_engine, settings.sionna,
                    progress)


def add_localization_option(parser: argparse.ArgumentParser) -> None:
    """``--localization``: where the believed pose comes from."""
    parser.add_argument("--localization", metavar="|".join(MODES),
                        help="the robot's pose: the simulator's (truth), wheel odometry, or odometry corrected by "
                             f"scan matching against its own map (default {DEFAULT_MODE})")


def controller_params(controller: str, params_file: str | None, overrides: list[str] | None) -> tuple:
    """Validated parameter overrides for ``controller`` as sorted (name, value) pairs."""
    cls = controller_class(controller)
    values = load_params_file(params_file, controller) if params_file else {}
    build(cls.Params, values, source=params_file)  # the file alone must be valid, named as the source
    values.update(parse_overrides(overrides, controller))
    params = build(cls.Params, values, source=params_file)
    return tuple(sorted((k, getattr(params, k)) for k in values))


def settings_from_args(args, plan=None, sources=()) -> TrialSettings:
    """TrialSettings from the shared options (physics and control rates, radio, survey, radio engine,
    faults, localization), checked before any work: a survey is read and validated for ``plan`` and
    its ``sources`` (whatever the controllers, even those that read no radio), or without a plan
    required to exist; with a plan, a traced engine's maps of the sources are made ready
    (:func:`prepare_radio`)."""
    sim = SimConfig()
    changes = {}
    if getattr(args, "physics_hz", None) is not None:
        changes["physics_hz"] = args.physics_hz
    if getattr(args, "control_hz", None) is not None:
        changes["control_hz"] = args.control_hz
    if getattr(args, "gui", False):
        from ..sim.display import require_display

        require_display()
        changes["gui"] = True
    if changes:
        sim = replace(sim, **changes)
    settings = {"sim": sim}
    if getattr(args, "radio", None):
        from ..config import load_yaml
        from ..radio import RadioConfig

        settings["radio"] = RadioConfig.from_mapping(load_yaml(args.radio), source=args.radio)
    if getattr(args, "survey", None):
        settings["survey"] = check_survey_file(args.survey, plan, sources)
    settings.update(radio_engine_settings(args))
    if getattr(args, "faults", None) or getattr(args, "fault", None):
        from .faults import load_faults

        settings["faults"] = load_faults(args.faults, args.fault)
    if getattr(args, "localization", None) is not None:
        settings["localization"] = LocalizationConfig(mode=check_mode(args.localization, "--localization"))
    trial_settings = TrialSettings(**settings)
    if plan is not None:
        prepare_radio(trial_settings, plan, sources)
    return trial_settings


def check_survey_file(path: str, plan=None, sources=()) -> str:
    """``path`` once the survey there is valid for ``plan`` with readings of each of ``sources``
    (without a plan: once it is a file)."""
    from pathlib import Path

    from ..radio.survey import check_survey

    if plan is not None:
        check_survey(path, plan, sources)
    elif not Path(path).is_file():
        raise InputError("survey file not found", source=str(path), key="--survey")
    return path


def check_seed(seed: int, option: str = "--seed") -> int:
    if seed < 0 or seed >= 2**63:
        raise InputError(f"expected a non-negative integer, got {seed}", key=option)
    return seed
