"""Files in and out: the data tables (twinlift.io.tables), the series and its files
(results), results folders written as transactions (outdir), the paper's figures (plots),
the replay page and animations (view), the progress bar (progress)."""
