"""The book's report machinery: Markdown pages, the squad index, the athlete report's notebook protocol.

``markdown`` (report sections, the squad page, a grid's page; every user string escaped),
``tables`` (squad-summary and grid rows, CSV), ``names`` (safe file names), ``notebook`` (the
papermill template ``athlete_report.ipynb``, shipped as package data, its result and tidy-up),
``kernel`` (one warm kernel per process for consecutive reports).
"""
