# One run, one job: one process resolves its config from the case defaults, the campaign
# profile and its sheet row (config.yaml, kept beside the run), then starts or resumes it. A
# run has no input files: the values of its own row and profile, passed as params, re-trigger
# it when edited, and Snakemake does not stat a sheet for every ready run at every choice of
# jobs.

rule simulate:
    # The run lives in working/ (not an output: Snakemake never deletes it), started or
    # resumed from its checkpoint by 'pfdem run --resume'; once finished, run.nc is a hard link
    # to it (the same file, no copy), so a campaign killed at any moment loses no iteration
    # but those after the last checkpoint. A run of an edited config is not resumed: --force
    # starts it again from iteration 0 in place of the old one.
    output:
        config=f"{RESULTS}/{{campaign}}/runs/{{run}}/config.yaml",
        run=f"{RESULTS}/{{campaign}}/runs/{{run}}/run.nc",
    params:
        case=lambda wc: campaign(wc)["definition"]["case"],
        sets=set_arguments,
        working=lambda wildcards, output: Path(output.run).parent / "working",
    conda:
        "../envs/pfdem.yaml"
    log:
        "logs/{campaign}/{run}/run.log",
    benchmark:
        f"{RESULTS}/{{campaign}}/runs/{{run}}/benchmark.tsv"
    threads: 1
    resources:
        runtime=profile_resource("runtime", 60),
        mem_mb=profile_resource("mem_mb", 2000),
    shell:
        "NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "
        "pfdem run --case {params.case:q} {params.sets} --save-config {output.config:q} "
        "-o {params.working:q}/run.nc --mkdir --resume --force --quiet > {log:q} 2>&1 "
        "&& ln -f {params.working:q}/run.nc {output.run:q}"
