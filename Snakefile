# monocopter calibration workflow: CFD -> polars -> tables -> calibration -> validation -> flights -> report.
#
#   snakemake -c2 --config fidelity=quick          # whole DAG in minutes (the README's main job)
#   snakemake -c2 --config fidelity=default        # what produced the shipped tables (hours)
#   snakemake --profile workflow/profiles/slurm --config fidelity=paper   # on a cluster
#   snakemake -c2 ship_tables --config fidelity=samara   # a 2-D-only level: the maple seed's section table
#
# Every rule calls a small command of the package (python -m monocopter....) or an
# OpenFOAM utility, so each stage also runs by hand; the package never imports the
# workflow.  Results go to results/<stage>/<fidelity>/ (git-ignored).
from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/solver.smk"
include: "workflow/rules/cfd2d.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/cfd3d.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/validate.smk"
include: "workflow/rules/flights.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        REPORT if HAS3D else expand(f"{TABLES}/{{section}}.json", section=SECTIONS),
    default_target: True
