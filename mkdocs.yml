site_name: t2a
site_description: Text to robotic assembly
repo_name: t2a
strict: true
theme:
  name: material
  features:
    - content.code.copy
nav:
  - Home: index.md
  - Architecture: architecture.md
  - Core models: models.md
  - Writing a plugin: plugins.md
  - Generators: generators.md
  - Discretize: discretize.md
  - Rendering: render.md
  - VLM tasks and providers: vlm.md
  - Assigners and feedback: assigners.md
  - Assembly plan: assembly.md
  - Pipeline and command line: pipeline.md
  - The 3D viewer: viewer.md
  - Evaluation: evaluation.md
  - Robot and executors: robot.md
  - Performance: performance.md
  - API reference: api.md
  - Changelog: changelog.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_source: false
            members_order: source
markdown_extensions:
  - admonition
  - tables
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
