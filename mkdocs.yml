site_name: pacro
site_description: A Barrett WAM balancing a 3-D spherical pendulum; matching URDF/MJCF models, validation, Crocoddyl MPC in closed loop with MuJoCo.
docs_dir: docs
site_dir: site
dev_addr: 127.0.0.1:8000
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - docs/_hooks.py
exclude_docs: |
  _hooks.py
nav:
  - Home: index.md
  - Installing: install.md
  - Models: models.md
  - Validation: validation.md
  - Control: control.md
  - Plant and sensing: plant.md
  - Experiments: experiments.md
  - Real logs: logs.md
  - Seeing runs: seeing.md
  - Gymnasium: gym.md
  - Real time: realtime.md
  - Extending pacro: extending.md
  - Design decisions: design.md
  - Benchmarks: benchmarks.md
  - API reference: api.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: google
            show_source: false
            members_order: source
            show_root_heading: false
            heading_level: 3
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
