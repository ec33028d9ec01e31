# The reduced-order model calibrated to this run's 3-D CFD table (monocopter calibrate): the
# physical correction and the GP, written where the run's tables are, so that validate, the
# trim band and the flights below use it (MONOCOPTER_TABLES/calibration/<vehicle>.json).


rule calibrate:
    input:
        cfd=f"{RES3D}/table/cfd3d_{FID}.csv",
        meta=f"{RES3D}/table/cfd3d_{FID}.json",
        tables=expand(f"{TABLES}/{{section}}.json", section=SECTIONS),
        vehicle=config["vehicle"],
    output:
        record=CALIBRATION,
        text=f"{TABLES}/calibration/{VEHICLE_NAME}.txt",
    params:
        py=PY,
        tables=parent_dir("tables", of="input"),
    log:
        f"{LOGS}/calibrate.log",
    benchmark:
        f"{BENCH}/calibrate.tsv"
    conda:
        "../envs/monocopter.yaml"
    threads: 2
    resources:
        mem_mb=3000,
        runtime=60,
    shell:
        "MONOCOPTER_TABLES={params.tables:q} {params.py:q} -m monocopter calibrate --vehicle {input.vehicle:q} "
        "--table {input.cfd:q} --jobs {threads} --out {output.record:q} > {output.text:q} 2> {log:q}"


rule trim_band:
    input:
        tables=expand(f"{TABLES}/{{section}}.json", section=SECTIONS),
        calibration=CALIBRATION,
        vehicle=config["vehicle"],
    output:
        json=f"{RESULTS}/hover/{FID}/trim_band.json",
    params:
        py=PY,
        tables=parent_dir("tables", of="input"),
    log:
        f"{LOGS}/trim_band.log",
    benchmark:
        f"{BENCH}/trim_band.tsv"
    conda:
        "../envs/monocopter.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    shell:
        "MONOCOPTER_TABLES={params.tables:q} {params.py:q} -m monocopter trim --vehicle {input.vehicle:q} "
        "--uncertainty --json > {output.json:q} 2> {log:q}"


localrules:
    ship_calibration,


# Calibrate against this fidelity's shipped 3-D table (tables/cfd3d/) with the shipped section
# tables and write the shipped record tables/calibration/<vehicle>.json, the one trim, fly and
# validate use by default.  Run explicitly:  snakemake -c1 --config fidelity=default ship_calibration
# (the record is not an output: Snakemake deletes outputs before a job, so a failed fit would
# lose the shipped one; the command writes it atomically, and its printed report beside it).
rule ship_calibration:
    input:
        cfd=f"tables/cfd3d/cfd3d_{FID}.csv",
        meta=f"tables/cfd3d/cfd3d_{FID}.json",
        sections=expand("tables/{section}.json", section=SECTIONS),
        vehicle=config["vehicle"],
    output:
        text=f"tables/calibration/{VEHICLE_NAME}.txt",
    params:
        py=PY,
        record=lambda wc, output: str(Path(output.text).with_suffix(".json")),
    log:
        f"{LOGS}/ship_calibration.log",
    benchmark:
        f"{BENCH}/ship_calibration.tsv"
    conda:
        "../envs/monocopter.yaml"
    threads: 2
    resources:
        mem_mb=3000,
        runtime=60,
    shell:
        "{params.py:q} -m monocopter calibrate --vehicle {input.vehicle:q} --table {input.cfd:q} --jobs {threads} "
        "--out {params.record:q} > {output.text:q} 2> {log:q}"
