# The targets users type (results/table6.csv, results/fig5.png, results/curves/table6.csv) are copies
# of the configured scale's own files under results/<scale>/. They are not committed (.gitignore):
# the published results are the per-scale folders, which a run at another scale never touches.

CURRENT_SCALE_NAMES = r"(table[126]|table1_(d4rl|robomimic)|controls|precision_check|fig6_[a-z0-9_]+)\.csv|fig[0-9a-z_]+\.(png|pdf)"


rule current_scale:
    input:
        f"{OUT}/{{name}}",
    output:
        "results/{name}",
    wildcard_constraints:
        name=CURRENT_SCALE_NAMES,
    localrule: True
    shell:
        "cp {input} {output}"


rule current_scale_curves:
    input:
        f"{OUT}/curves/{{experiment}}.csv",
    output:
        "results/curves/{experiment}.csv",
    wildcard_constraints:
        experiment=r"[A-Za-z0-9_]+",
    localrule: True
    shell:
        "cp {input} {output}"
