site_name: reachlab
site_description: Optimisation-based full-body reaching (Sha & Thomas) on Pinocchio — ingest, simulate, compare, fit.
repo_url: https://github.com/reachlab/reachlab
edit_uri: ""
docs_dir: docs
site_dir: site
strict: true
theme:
  name: readthedocs
  navigation_depth: 3
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - User guide:
      - Ingest your data: guide/ingest.md
      - When the input is wrong: guide/bad-input.md
      - Simulations: guide/simulations.md
      - Your own cost function: guide/cost-functions.md
      - Which cost explains each subject (fit): guide/fitting.md
      - Sweeps and clusters: guide/sweeps.md
      - The study viewer and trial plots: guide/viewer.md
  - File formats: formats.md
  - Methods and what reproduces: methods.md
  - API reference:
      - reachlab: api/reachlab.md
      - reachlab.io: api/io.md
      - reachlab.ingest: api/ingest.md
      - reachlab.kinematics: api/kinematics.md
      - reachlab.body: api/body.md
      - reachlab.settings: api/settings.md
      - reachlab.simulation: api/simulation.md
      - reachlab.synth: api/synth.md
      - reachlab.stats: api/stats.md
      - reachlab.figures: api/figures.md
      - reachlab.report: api/report.md
      - reachlab.viewer: api/viewer.md
  - Architecture: architecture.md
  - Internal contracts: CONTRACTS.md
  - Benchmarks: benchmarks.md
hooks:
  - docs/hooks/api_pages.py
exclude_docs: |
  hooks/
markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code
  - attr_list
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            heading_level: 3
            members_order: source
            show_signature_annotations: false
            separate_signature: true
            filters: ["!^_"]
