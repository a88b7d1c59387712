# One run, one job: resolve its config from the case defaults, the campaign profile and its
# sheet row (config.yaml, kept beside the run), then start or resume it. A run has no input
# files: the values of its own row and profile, passed as params, re-trigger it when edited,
# and Snakemake does not stat a sheet for every ready run at every choice of jobs.


rule simulate:
    # The run lives in working/ (not an output: Snakemake never deletes it), started or
    # resumed from its checkpoint by 'pfdem run --resume'; once finished, run.nc is a hard link
    # to it (the same file, no copy), so a campaign killed at any moment loses no iteration
    # but those after the last checkpoint. working/config.yaml is the config its run was
    # started with: a run of an edited config starts again in an emptied working/.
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
        "pfdem defaults {params.case:q} {params.sets} > {output.config:q} 2> {log:q} && "
        "if ! cmp -s {output.config:q} {params.working:q}/config.yaml; then "
        "rm -rf {params.working:q} && mkdir -p {params.working:q} "
        "&& cp {output.config:q} {params.working:q}/config.yaml; fi && "
        "NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "
        "pfdem run {output.config:q} -o {params.working:q}/run.nc --resume --quiet >> {log:q} 2>&1 "
        "&& ln -f {params.working:q}/run.nc {output.run:q}"
