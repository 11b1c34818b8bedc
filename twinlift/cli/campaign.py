"""`twinlift-campaign CAMPAIGN.yaml --out DIR`: Monte Carlo samples or an envelope sweep of a mission.

    twinlift-campaign CAMPAIGN.yaml --out DIR [--workers N] [--scheduler tcp://HOST:PORT]
                      [--resume | --overwrite] [--save-series] [--no-figures] [--dry-run]

Every sample is validated before anything flies; then the samples fly on an embedded Dask
cluster (one worker process per core) or, with --scheduler, on an existing one. Each
finished sample is journaled at once (DIR/.journal.jsonl); --resume continues a campaign
that was killed or interrupted, with no sample lost or flown twice. Writes into DIR:
  runs.parquet      one row per sample: the varied values, every scorecard metric, the
                    status of each paper claim and check, complete, failure kind, cause
                    and time, wall time, worker
  campaign.json     provenance: versions, the campaign and the mission as loaded, the
                    command line, the sample table, start and end time, the cluster
  summary.txt       the table printed at the end (median, 5th and 95th percentiles of the
                    key metrics, failures by kind)
  fig_*.png         histograms, each key metric against each varied name, the flight
                    envelope of a grid
  samples/<id>.parquet  with --save-series: each sample's series
Exit status: 0 done (samples that stopped are results, not errors); 2 bad input (the
campaign file, a sample's mission, arguments, a folder in the way, --resume of another
campaign); 5 the results cannot be written, or the folder is in use; 6 the Dask cluster
cannot be used; 130/143 interrupted by SIGINT/SIGTERM: the samples done are written,
--resume continues. docs/campaigns.md has the details and examples.
"""

from __future__ import annotations

import argparse
import sys

from . import common


def _parser():
    ap = argparse.ArgumentParser(prog="twinlift-campaign", description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="campaign file (YAML)")
    ap.add_argument("--out", help="output folder (default: results/<campaign file name>)")
    ap.add_argument("--workers", type=int, metavar="N",
                    help="worker processes of the embedded cluster (default: one per core)")
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="fly on an existing Dask cluster (tcp://HOST:PORT of `dask scheduler`)")
    ap.add_argument("--resume", action="store_true", help="continue the campaign in --out (killed or interrupted)")
    ap.add_argument("--overwrite", action="store_true",
                    help="start again in a folder holding a campaign (only the campaign's own files are removed)")
    ap.add_argument("--save-series", action="store_true", help="write each sample's series as samples/<id>.parquet")
    ap.add_argument("--no-figures", action="store_true", help="skip the figures")
    ap.add_argument("--retries", type=int, default=2, metavar="N",
                    help="times Dask retries a sample whose task raised (default 2; a dead worker's sample "
                         "is always rescheduled)")
    ap.add_argument("--dry-run", action="store_true",
                    help="validate every sample and print the sample table; fly nothing")
    ap.add_argument("--quiet", action="store_true", help="no progress bar (the table is still printed)")
    common.standard_options(ap, "twinlift-campaign")
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    return common.run("twinlift-campaign", _run, args, debug=args.debug)


def _run(args) -> int:
    from pathlib import Path

    from ..io import results
    from ..campaign import Campaign
    from ..errors import ConfigError

    results.ignore_file_size_signal()
    if args.retries < 0:
        raise ConfigError(f"--retries {args.retries}: expected an integer >= 0")
    c = Campaign.from_yaml(args.campaign)
    if args.dry_run:
        c.validate()
        print(f"twinlift-campaign: {args.campaign}: {c.size} samples of {c.mission_path}, all valid")
        for i in range(c.size):
            print(f"  {i:6d}  " + " ".join(f"--set {s}" for s in c.set_items(i)))
        return 0
    out = args.out or str(Path("results") / Path(args.campaign).stem)
    def announce():   # once the samples are valid and the scheduler answered: a refusal announces nothing
        if not args.quiet:
            where = f"the Dask cluster at {args.scheduler}" if args.scheduler else \
                f"an embedded Dask cluster of {args.workers or 'one worker per core'}" + \
                (" workers" if args.workers else "")
            common._say(f"twinlift-campaign: {args.campaign}: {c.size} samples of {c.mission_path} on {where}; "
                        f"results in {out}")
    res = c.run(out, workers=args.workers, scheduler=args.scheduler, resume=args.resume, overwrite=args.overwrite,
                progress=not args.quiet, save_series=args.save_series, figures=not args.no_figures,
                retries=args.retries, command=sys.argv, given_as="--out" if args.out else "output folder",
                on_start=announce)
    print(res.table)
    common._say(f"twinlift-campaign: results in {out} (runs.parquet, campaign.json, summary.txt"
                f"{', figures' if not args.no_figures else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
