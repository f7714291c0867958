# navfw's documentation site. Build it with:  pip install ".[docs]" && mkdocs build --strict
# (.ci/run does; --strict turns broken links and anchors into errors). `mkdocs serve` previews it.
site_name: navfw
site_description: A plugin framework for 2-D robot navigation with fair planner comparisons.
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  _hooks/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

hooks:
  - docs/_hooks/navfw_reference.py

validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences:
      custom_fences:
        - name: mermaid
          class: mermaid
          format: !!python/name:pymdownx.superfences.fence_code_format

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            docstring_style: google
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            filters: ["!^_"]

# Pages that other branches add (plugin guide, plugin contract, SE(2), speed, reliability, the
# conformance kit's API page) join this nav when present: OPTIONAL_PAGES in docs/_hooks/.
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Using navfw:
      - Running: running.md
      - CLI reference: cli.md
      - Worlds, maps and scenes: worlds.md
      - Planners: planners.md
      - Robots, controllers, estimators: robots-controllers.md
      - Python API: python-api.md
      - Results (result.json): results.md
      - Headings and car-like robots (SE(2)): se2.md
      - Oriented runs and comparisons: kinematic.md
      - "Reliability: limits, kills, exit codes": reliability.md
  - Benchmarking:
      - Bench, compare, reports: benchmarking.md
      - The standard suite (navfw suite): suite.md
      - Planner Arena: planner-arena.md
      - Speed of the grid planners: speed.md
      - Measurements: measurements.md
  - Writing plugins:
      - Plugin guide (navfw new, navfw check): plugin-guide.md
      - Plugin examples: plugin-examples.md
      - The plugin contract: plugin-contract.md
  - Working on navfw:
      - Architecture: architecture.md
      - Contributing: contributing.md
  - API reference:
      - Running from Python: api/running.md
      - Interfaces: api/interfaces.md
      - Types: api/types.md
      - Errors and exit codes: api/errors.md
      - Noise, angles, parsing: api/helpers.md
      - Poses and footprints: api/pose-footprint.md
      - Parameters: api/params.md
      - Grids: api/grid.md
      - Layers and moved paths: api/house.md
      - Conformance kit (navfw.testing): api/testing.md
  - Glossary: glossary.md
