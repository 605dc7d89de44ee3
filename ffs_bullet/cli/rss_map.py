"""``ffs-bullet rss-map``: the 1 m-averaged RSS map of a world's sources, their realism statistics,
and survey files written from the model, into the ``--out`` folder."""

from __future__ import annotations

from ..config import load_yaml
from ..experiments.files import output_dir
from ..experiments.options import add_radio_engine_options, check_seed, radio_engine_settings
from ..world import load_world
from .common import add_json, add_out, add_source, add_world, emit_json, sources_of

HELP = "RSS contour map (paper Fig. 1), realism statistics and model surveys of a world's sources"


def add_arguments(p) -> None:
    add_world(p)
    add_source(p)
    add_out(p, "out/rss-map", "output folder: a map rss_<world>_<source>.png per source, and the survey")
    p.add_argument("--stats", action="store_true", help="print the realism statistics")
    p.add_argument("--write-survey", action="store_true",
                   help="also write survey_<world>.csv from the radio engine (0.6096 m cells), usable as --survey FILE")
    p.add_argument("--seed", type=int, default=0, help="seed of the survey's measurement noise")
    p.add_argument("--radio", metavar="FILE", help="YAML file of radio-model settings (default: the model's own)")
    add_radio_engine_options(p)
    add_json(p)


def run(args) -> int:
    from ..radio import RadioConfig
    from ..radio.rssmap import rss_report
    from ..radio.survey import model_survey, write_survey

    seed = check_seed(args.seed)
    plan = load_world(args.world)
    sources = [plan.source(n) for n in sources_of(plan, args.source)]
    cfg = RadioConfig.from_mapping(load_yaml(args.radio), source=args.radio) if args.radio else RadioConfig()
    engine = radio_engine_settings(args)
    name, engine_cfg = engine.get("radio_engine", "image"), engine.get("sionna")
    out = output_dir(args.out)
    reports = {}
    for src in sources:
        reports[src.name] = report = rss_report(plan, src, cfg, out / f"rss_{plan.name}_{src.name}.png", name,
                                                  engine_cfg)
        if args.stats:
            _print_stats(plan.name, src.name, report)
        print(f"map: {report['map']}")
    result = {"world": plan.name, "radio_engine": name}
    if args.write_survey:
        rows = model_survey(plan, sources, cfg, seed, engine=name, engine_cfg=engine_cfg)
        result["survey"] = str(write_survey(out / f"survey_{plan.name}.csv", rows))
        print(f"survey: {result['survey']}")
    for report in reports.values():
        report.pop("local_maxima_xy")
    if len(sources) == 1:
        result.update(source=sources[0].name, **reports[sources[0].name])
    else:
        result["sources"] = reports
    if args.json:
        emit_json(result)
    return 0


def _print_stats(world: str, source: str, report: dict) -> None:
    print(f"{world} source {source}:")
    for key, value in report.items():
        if key in ("map", "local_maxima_xy"):
            continue
        if isinstance(value, float):
            value = f"{value:.3f}"
        elif isinstance(value, list):
            value = ", ".join(f"{v:g}" for v in value) or "-"
        print(f"  {key:>22}: {value}")
