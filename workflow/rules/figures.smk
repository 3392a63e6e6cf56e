# Figures from the long-format curves (seaborn, mean ± 1 std over seeds).


rule fig5:
    input:
        "results/curves/table2.csv",
    output:
        png="results/fig5.png",
        pdf="results/fig5.pdf",
    log:
        "results/logs/figures/fig5.log",
    script:
        "../scripts/make_figure.py"


rule fig6:
    input:
        "results/curves/fig6_lambda.csv",
        "results/curves/fig6_reward_steps.csv",
    output:
        png="results/fig6.png",
        pdf="results/fig6.pdf",
    log:
        "results/logs/figures/fig6.log",
    script:
        "../scripts/make_figure.py"
