# The documentation site: mkdocs build --strict (CI, .ci/run), mkdocs serve (README).
# pip install -e '.[docs]'
site_name: trackfw
site_description: Configurable multi-sensor, multi-object tracking in Python
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - docs/hooks/repo_files.py       # the gallery's figures, copied from experiments/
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
              warn_unknown_params: false    # pydantic fields are documented as Parameters
              warn_missing_types: false     # the types are the annotations, shown in signatures
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: true
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
exclude_docs: |
  hooks/
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Guide:
      - Command-line use: usage.md
      - Search-based tuning: tuning.md
      - Scene viewer (rerun): viewer.md
      - Export to Stone Soup and MATLAB: interop.md
      - Using the library: library.md
      - Recordings: recording.md
      - Simulator: simulator.md
      - Calibration: calibration.md
      - Reliability: reliability.md
  - Methods:
      - The algorithm: algorithm.md
      - Association: association.md
      - Random finite sets (GM-PHD): rfs.md
      - Non-linear models: nonlinear.md
      - Evaluation: evaluation.md
      - Architecture: architecture.md
  - Gallery: gallery.md
  - API reference:
      - Overview: api/index.md
      - trackfw: api/trackfw.md
      - Tracker and track table: api/tracker.md
      - Motion models: api/motion.md
      - Sensor models: api/sensors.md
      - Gates: api/gating.md
      - Association: api/association.md
      - Random-finite-set trackers: api/rfs.md
      - Track management: api/management.md
      - Ego compensation: api/ego.md
      - Kalman kernels and geometry: api/kalman.md
      - Frames and sequencing: api/frames.md
      - Recordings: api/recording.md
      - Converters: api/convert.md
      - Simulator: api/simulate.md
      - Faults: api/faults.md
      - Evaluation: api/evaluation.md
      - Multi-object metrics: api/mot.md
      - Tuning objective: api/objective.md
      - Pipeline, calibration, plotting: api/pipeline.md
      - Scene viewer: api/viz.md
      - Export: api/interop.md
      - Building, files, errors, manifest, bounded YAML: api/builder.md
