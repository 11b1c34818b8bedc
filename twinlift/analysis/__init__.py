"""What a run is judged against: the scorecard of summary.json (the paper's claims, the
project's checks, metrics; twinlift.analysis.scorecard) and the published tables
(references)."""
