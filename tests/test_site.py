"""The results site: built by the DAG with `mkdocs build --strict` from the smoke results in a temporary
copy, every Table 6 cell on its page, nothing loaded from outside the site, and a real browser
(headless Chromium over a 127.0.0.1 static server) that loads every page, decodes every image and
navigates to every table and figure page."""

import functools
import http.server
import os
import re
import shutil
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urljoin, urlparse

import pandas as pd
import pytest

from ipl.site.render import ARTIFACTS, fmt_pm
from test_workflow import job_counts, snakemake

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
SITE_NAME = "IPL reproduction"
# Every table and figure page the navigation must reach.
ARTIFACT_PAGES = sorted(a.page.replace(".md", ".html") for a in ARTIFACTS if a.page)


# The pictures the smoke DAG can draw (from Tables 6 and 2, the controls, Figures 5 and 6's MetaWorld sweeps).
SMOKE_PICTURES = ("paper_vs_ours", "table6_curves", "table2_curves", "controls_curves", "fig6_available")


@pytest.fixture(scope="module")
def site(smoke_workdir):
    """The smoke workdir after `snakemake --cores 2 site`, first without the pictures (the site never
    needs them), then after `snakemake pictures` and `site` again; returns the built HTML folder."""
    snakemake(smoke_workdir, "--cores", "2", "site", "--config", "scale=smoke")
    drawn = sorted(p.name for p in (smoke_workdir / "site_html/assets/figures").glob("*.png"))
    assert not [p for p in drawn if p.removesuffix(".png") in SMOKE_PICTURES], f"pictures before they were drawn: {drawn}"
    snakemake(smoke_workdir, "--cores", "2", "pictures", "--config", "scale=smoke")
    snakemake(smoke_workdir, "--cores", "2", "site", "--config", "scale=smoke")
    return smoke_workdir / "site_html"


class _Page(HTMLParser):
    """Collects the resource URLs, the links and the Table cells of one HTML page."""

    # Attributes that make the browser fetch something (an <a href> is a link, not a resource).
    RESOURCE_ATTRS = {"script": ("src",), "img": ("src", "srcset"), "source": ("src", "srcset"),
                      "link": ("href",), "iframe": ("src",), "video": ("src", "poster"), "audio": ("src",),
                      "embed": ("src",), "object": ("data",), "input": ("src",), "track": ("src",)}

    def __init__(self):
        super().__init__()
        self.resources, self.links, self.styles = [], [], []
        self.cells: dict[str, list[tuple[str, str]]] = {}
        self._row = None
        self._cell = None
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        for name in self.RESOURCE_ATTRS.get(tag, ()):
            if attrs.get(name):
                values = [v.strip().split()[0] for v in attrs[name].split(",") if v.strip()] if name == "srcset" \
                    else [attrs[name]]
                self.resources += [(tag, v) for v in values]
        if tag == "a" and attrs.get("href"):
            self.links.append(attrs["href"])
        if attrs.get("style"):
            self.styles.append(attrs["style"])
        if tag == "style":
            self._in_style = True
        if tag == "tr" and "data-cell" in attrs:
            self._row = attrs["data-cell"]
            self.cells[self._row] = []
        if tag == "td" and self._row is not None:
            self._cell = [attrs.get("class") or "", ""]

    def handle_endtag(self, tag):
        if tag == "style":
            self._in_style = False
        if tag == "td" and self._cell is not None:
            self.cells[self._row].append((self._cell[0], " ".join(self._cell[1].split())))
            self._cell = None
        if tag == "tr":
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data
        if self._in_style:
            self.styles.append(data)


def parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def is_external(url: str) -> bool:
    return bool(re.match(r"^(https?:)?//", url.strip(), re.IGNORECASE))


CSS_URL = re.compile(r"""url\(\s*['"]?([^'")]+)""", re.IGNORECASE)
CSS_IMPORT = re.compile(r"""@import\s+['"]([^'"]+)""", re.IGNORECASE)


def css_urls(text: str) -> list[str]:
    return [u for u in CSS_URL.findall(text) + CSS_IMPORT.findall(text) if not u.startswith("data:")]


# ------------------------------------------------------------------------------------------------
# The build


@pytest.mark.slow
def test_site_builds_strict_from_smoke_results(site):
    log = (site.parent / "results/logs/site/mkdocs.log").read_text()
    assert "WARNING" not in log and "Aborted" not in log, log
    for page in ["index.html", "official-code.html", "provenance.html", *ARTIFACT_PAGES]:
        assert (site / page).is_file(), page
    # Sources and HTML live in different folders; figures ship as PNG (page) and PDF (download).
    assert (site.parent / "site" / "index.md").is_file() and not (site / "index.md").exists()
    # The smoke DAG has no D4RL / RoboMimic files: Figure 6 there is its MetaWorld panels (fig6_metaworld).
    for figure in ("fig5", "fig6_metaworld"):
        assert (site / f"assets/figures/{figure}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (site / f"assets/figures/{figure}.pdf").read_bytes()[:4] == b"%PDF"
    # Every results CSV is downloadable.
    results = site.parent / "results"
    expected = [p.name for p in results.glob("*.csv")] + [f"curves-{p.name}" for p in (results / "curves").glob("*.csv")]
    assert sorted(expected) and all((site / "assets/downloads" / name).is_file() for name in expected)


@pytest.mark.slow
def test_pictures_are_drawn_at_their_scale_and_shown_on_their_pages(site):
    results = site.parent / "results/smoke"
    for picture in SMOKE_PICTURES:
        assert (results / f"{picture}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", picture
        assert (site / f"assets/figures/{picture}.png").read_bytes() == (results / f"{picture}.png").read_bytes()
    # The full Figure 5 and Figure 6 (MetaWorld) exist at smoke, so their "from the runs that exist" pictures
    # are not shown beside them.
    pages = {"index.html": ["paper_vs_ours"], "tables/table6.html": ["paper_vs_ours", "table6_curves"],
             "tables/table2.html": ["table2_curves"], "tables/controls.html": ["controls_curves"],
             "figures/fig5.html": ["fig5"], "figures/fig6_metaworld.html": ["fig6_metaworld"]}
    for page, pictures in pages.items():
        html = (site / page).read_text()
        for picture in pictures:
            assert f'data-picture="{picture}"' in html, (page, picture)
        assert "fig6_metaworld_available" not in html and "fig5_available" not in html, page


@pytest.mark.slow
def test_pictures_never_train(site):
    """Like the site, the pictures declare no result as an input: after a change to the training jobs
    (here their grouping) `snakemake pictures` plans no training, and it is up to date."""
    cwd = site.parent
    assert "Nothing to be done" in (lambda o: o.stdout + o.stderr)(snakemake(cwd, "-n", "pictures", "--config", "scale=smoke"))
    out = snakemake(cwd, "-n", "pictures", "--config", "scale=smoke", "group_size=1")
    counts = job_counts(out.stdout + out.stderr)
    assert not [rule for rule in counts if rule.startswith("train_") or rule in ("make_dataset", "curves")], counts


@pytest.mark.slow
def test_table6_page_shows_every_cells_paper_and_reproduced_value(site):
    table6 = pd.read_csv(site.parent / "results/smoke/table6.csv")
    cells = parse(site / "tables/table6.html").cells
    assert len(table6) == 48 and len(cells) == 48
    for row in table6.itertuples():
        cell_id = f"{row.task}|{row.method}|{row.arch}|{row.query_size}"
        assert cell_id in cells, cell_id
        by_class = {cls: text for cls, text in cells[cell_id]}
        assert by_class["num paper"] == fmt_pm(row.paper_mean, row.paper_std), cell_id
        assert by_class["num ours"].startswith(fmt_pm(row.paper_stat_mean, row.paper_stat_std)), cell_id
        assert row.verdict in [text for _, text in cells[cell_id]], cell_id
    # The page states its scale.
    assert "Scale: smoke" in (site / "tables/table6.html").read_text()


@pytest.mark.slow
def test_table2_paper_numbers_are_shown_as_missing(site):
    cells = parse(site / "tables/table2.html").cells
    assert len(cells) == 40
    assert all(dict(c)["num paper"] == "missing" for c in cells.values())


@pytest.mark.slow
def test_no_page_loads_anything_from_outside_the_site(site):
    pages = sorted(site.rglob("*.html"))
    assert len(pages) >= len(ARTIFACT_PAGES) + 3
    for path in pages:
        page = parse(path)
        # mkdocs writes 404.html with root-absolute paths, for servers that show it at any depth.
        relative = path.name != "404.html"
        for tag, url in page.resources:
            assert not is_external(url), f"{path.relative_to(site)}: <{tag}> loads {url}"
            assert not (relative and url.startswith("/")), f"{path.relative_to(site)}: <{tag}> {url} is not relative"
        for style in page.styles:
            assert not any(is_external(u) for u in css_urls(style)), f"{path.relative_to(site)}: style loads {style}"
        # Outbound <a> links are fine; links inside the site must be relative.
        for link in page.links:
            assert not (relative and link.startswith("/")), f"{path.relative_to(site)}: link {link} is not relative"
    for css in site.rglob("*.css"):
        external = [u for u in css_urls(css.read_text(encoding="utf-8")) if is_external(u)]
        assert not external, f"{css.relative_to(site)} loads {external}"


@pytest.mark.slow
def test_site_rule_never_retrains_results_of_another_scale(site):
    """`snakemake site` at the default (paper) scale over smoke results plans no training: the
    results of another scale are read, not declared as inputs that this scale would rebuild."""
    out = snakemake(site.parent, "-n", "site")
    counts = job_counts(out.stdout + out.stderr)
    assert not [rule for rule in counts if rule.startswith("train_") or rule == "make_dataset"], counts


@pytest.mark.slow
def test_site_rule_never_retrains_after_the_training_commands_change(site):
    """At the results' own scale too: after a change that alters the training jobs (here: how runs
    are grouped into jobs, as a code update might), `snakemake site` still plans no training."""
    out = snakemake(site.parent, "-n", "site", "--config", "scale=smoke", "group_size=1")
    counts = job_counts(out.stdout + out.stderr)
    assert not [rule for rule in counts if rule.startswith("train_") or rule == "make_dataset"], counts


@pytest.mark.slow
def test_site_rebuilds_when_a_result_changes(site):
    table = site.parent / "results/smoke/table6.csv"
    again = snakemake(site.parent, "-n", "site", "--config", "scale=smoke")
    assert "Nothing to be done" in again.stdout + again.stderr
    original, stat = table.read_bytes(), table.stat()
    try:
        # Snakemake ignores a newer mtime with unchanged content, so change the content.
        table.write_bytes(original + b"\n")
        out = snakemake(site.parent, "-n", "site", "--config", "scale=smoke")
        assert {"site_pages", "site"} <= set(job_counts(out.stdout + out.stderr))
    finally:
        table.write_bytes(original)
        os.utime(table, (stat.st_atime, stat.st_mtime))


# ------------------------------------------------------------------------------------------------
# A real browser


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    statuses: dict[str, int]

    def log_message(self, *args):
        pass

    def do_GET(self):
        del self.headers["If-Modified-Since"]  # always a full 200 response, so every load shows its status
        super().do_GET()

    def send_response(self, code, message=None):
        self.statuses[urlparse(self.path).path] = code
        super().send_response(code, message)


@pytest.fixture(scope="module")
def server(site):
    """The built site on a static server bound to 127.0.0.1 only."""
    handler = type("Handler", (_QuietHandler,), {"statuses": {}})
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(handler, directory=str(site)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_port}/", handler.statuses
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture(scope="module")
def browser():
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not shutil.which(p)]
    if missing:
        pytest.skip(f"headless Chromium not installed ({', '.join(missing)} missing): "
                    "apt-get install chromium chromium-driver (CI does)")
    webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed (pip install -e '.[test]')")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM  # a fixed binary and driver: Selenium Manager never downloads
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--window-size=1400,1000"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


def _requested_urls(driver) -> list[str]:
    """Every URL the browser asked for since the last call (DevTools Network events)."""
    import json

    urls = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message.get("method") == "Network.requestWillBeSent":
            urls.append(message["params"]["request"]["url"])
    return urls


def _load(driver, url):
    driver.get(url)
    driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "const images = Array.from(document.images);"
        "Promise.all(images.map(i => i.decode().catch(() => null))).then(() => done(true));"
    )


@pytest.mark.slow
def test_browser_loads_every_page_and_image_and_reaches_every_artifact(site, server, browser):
    from selenium.webdriver.support.ui import WebDriverWait

    base, statuses = server
    _load(browser, base + "index.html")
    nav = browser.execute_script(
        "return Array.from(document.querySelectorAll('nav.md-nav--primary a.md-nav__link[href]'))"
        ".map(a => a.href.split('#')[0]);"
    )
    pages = sorted({urlparse(u).path.lstrip("/") or "index.html" for u in nav})
    assert set(ARTIFACT_PAGES) <= set(pages), f"navigation misses {sorted(set(ARTIFACT_PAGES) - set(pages))}"
    assert {"index.html", "official-code.html", "provenance.html"} <= set(pages)

    images_seen = 0
    for page in pages:
        _load(browser, urljoin(base, page))
        assert statuses.get("/" + page) == 200, f"{page}: HTTP {statuses.get('/' + page)}"
        assert SITE_NAME in browser.title, f"{page}: title {browser.title!r}"
        assert browser.find_element("css selector", "article h1").text.strip(), page
        images = browser.execute_script(
            "return Array.from(document.images).map(i => [i.currentSrc || i.src, i.complete, i.naturalWidth, i.alt]);"
        )
        for src, complete, width, alt in images:
            assert complete and width > 0, f"{page}: image {src} did not decode"
            if "/assets/figures/" in src:  # the pipeline's figures and pictures (not the theme's logo)
                assert alt.strip(), f"{page}: image {src} has no alt text"
                caption = browser.execute_script(
                    "const i = Array.from(document.images).find(i => (i.currentSrc || i.src) === arguments[0]);"
                    "const f = i.closest('figure'); return f ? f.innerText : '';", src)
                assert "snakemake --cores 2" in caption, f"{page}: image {src} has no regenerate command"
        images_seen += len([i for i in images if "/assets/figures/" in i[0]])
    assert images_seen >= 2 + len(SMOKE_PICTURES)  # Figures 5 and 6, and the pictures

    # Every request of the session went to the local server (or stayed inside the page: data:, blob:).
    for url in _requested_urls(browser):
        parsed = urlparse(url)
        assert parsed.scheme in ("data", "blob") or parsed.hostname == "127.0.0.1", f"request to {url}"
    severe = [e for e in browser.get_log("browser") if e.get("level") == "SEVERE"]
    assert not severe, severe

    # Clicking through the navigation from the home page reaches every table and figure page.
    for page in ARTIFACT_PAGES:
        _load(browser, base + "index.html")
        link = next(a for a in browser.find_elements("css selector", "nav.md-nav--primary a.md-nav__link[href]")
                    if a.get_attribute("href").split("#")[0] == urljoin(base, page))
        link.click()
        WebDriverWait(browser, 30).until(lambda d: urlparse(d.current_url).path == "/" + page
                                         and d.execute_script("return document.readyState") == "complete")
        assert browser.find_element("css selector", "article h1").text.strip(), page


@pytest.mark.slow
def test_browser_opens_the_built_folder_from_disk(site, browser):
    browser.get((site / "figures/fig5.html").as_uri())
    images = browser.execute_script("return Array.from(document.images).map(i => [i.src, i.naturalWidth]);")
    assert images and all(src.startswith("file://") and width > 0 for src, width in images), images
    table6 = browser.execute_script("return document.querySelector('a[href$=\"table6.html\"]').href;")
    browser.get(table6)
    assert len(browser.find_elements("css selector", "tr[data-cell]")) == 48


# ------------------------------------------------------------------------------------------------
# Status-matrix fields on a synthetic results tree (fast, no DAG)


def test_status_fields_come_from_runs_and_benchmarks(tmp_path):
    import json

    import yaml

    from ipl.analysis.stats import CELL_STAT_COLUMNS
    from ipl.plan import experiment_records, plan_jobs
    from ipl.site.render import ARTIFACT_BY_ID, Evidence, artifact_status, render_site, scale_description

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config/config.yaml").read_text())
    config["scale"] = "quick"
    records = experiment_records(config, "table6", "quick")
    jobs = [j for j in plan_jobs(config, "quick") if any(r.curve == records[0]["path"] for r in j.runs)]
    job = jobs[0]
    # One job's runs finished; every other run of Table 6 is missing.
    for i, run in enumerate(job.runs):
        folder = tmp_path / run.run_dir
        folder.mkdir(parents=True)
        (folder / "curve.csv").write_text("step,success_rate\n0,0.0\n")
        meta = {"method": run.method, "task": run.task, "seed": run.seed, "query_size": run.query_size,
                "variant": "paper", "steps": 25000, "dataset": job.dataset, "dataset_sha256": "ab" * 32,
                "dataset_seed": 0, "eval_stop_on_success": True, "git_revision": "0123456789abcdef-dirty",
                "finished_utc": f"2026-01-0{1 + i % 2}T10:00:00+00:00", "ensemble_members": len(job.runs)}
        (folder / "meta.json").write_text(json.dumps(meta))
    bench = tmp_path / f"results/benchmarks/quick/train/{job.name}.tsv"
    bench.parent.mkdir(parents=True)
    bench.write_text("s\th:m:s\tmax_rss\tcpu_time\n4000.0\t1:06:40\t900.0\t7200.0\n")
    data_bench = tmp_path / "results/benchmarks/data" / Path(job.dataset).parent.name / f"{Path(job.dataset).stem}.tsv"
    data_bench.parent.mkdir(parents=True)
    data_bench.write_text("s\th:m:s\tmax_rss\tcpu_time\n170.0\t0:02:50\t500.0\t180.0\n")
    table = pd.DataFrame([{**{k: r[k] for k in ("task", "method", "arch", "query_size")}, "scale": "quick",
                           "verdict": "agrees" if i % 2 else "differs"} for i, r in enumerate(records)])
    for column in ("n_seeds", *CELL_STAT_COLUMNS[1:], "paper_mean", "paper_std", "paper_source", "diff"):
        table[column] = float("nan")
    (tmp_path / "results/quick").mkdir(parents=True)
    table.drop_duplicates(subset=["task", "method", "arch", "query_size"]).to_csv(tmp_path / "results/quick/table6.csv", index=False)

    evidence = Evidence(tmp_path, config)
    status = artifact_status(tmp_path, config, evidence, ARTIFACT_BY_ID["table6"])
    assert status["state"] == "partial" and status["scale"] == "quick" and status["variant"] == "paper"
    assert (status["done"], status["planned"]) == (len(job.runs), len(records))
    assert status["finished"] == "2026-01-02T10:00:00+00:00"
    assert status["revisions"] == [("0123456789abcdef-dirty", len(job.runs))]
    assert status["cost"]["jobs"] == 1 and status["cost"]["cpu_seconds"] == 7200.0
    assert status["cost"]["data_cpu_seconds"] == 180.0
    assert status["verdicts"] == {"agrees": 24, "differs": 24}
    fig3 = artifact_status(tmp_path, config, evidence, ARTIFACT_BY_ID["fig3"])
    assert fig3["state"] == "not yet" and "data not available" in fig3["reason"]  # no resources/ under tmp_path
    # Both scales end episodes at the first success (config/config.yaml), so it is no departure of quick's.
    assert not any("first success" in d for d in scale_description(config, "quick")["departures"])

    # The rendered pages say so: CPU-hours, the stop-on-success warning, the quick-scale banner.
    shutil.copytree(Path(__file__).resolve().parents[1] / "workflow/resources", tmp_path / "workflow/resources")
    templates = Path(__file__).resolve().parents[1] / "workflow/templates"
    render_site(tmp_path, config, templates, tmp_path / "site", tmp_path / "workflow/resources/discrepancies.yaml")
    home = (tmp_path / "site/index.md").read_text()
    assert '<tr data-artifact="table6">' in home and "2.00 train + 0.050 data" in home and "partial" in home
    page = (tmp_path / "site/tables/table6.md").read_text()
    assert "Evaluation stopped at the first success" in page and "Scale: quick" in page


def test_table6_page_lists_the_paper_scale_cells_finished_so_far(tmp_path):
    import yaml

    from ipl.analysis.stats import CELL_STAT_COLUMNS
    from ipl.plan import experiment_records
    from ipl.site.render import render_site

    repo = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    config["scale"] = "quick"
    records = experiment_records(config, "table6", "quick")
    cells = pd.DataFrame([{k: r[k] for k in ("task", "method", "arch", "query_size")} for r in records]).drop_duplicates()
    for record in records:  # every quick run finished, so the page shows the quick table
        folder = tmp_path / record["path"].rsplit("/", 1)[0]
        folder.mkdir(parents=True)
        (folder / "curve.csv").write_text("step,success_rate\n0,0.0\n")
        (folder / "meta.json").write_text('{"git_revision": "0123456789abcdef"}')
    for column in (*CELL_STAT_COLUMNS[1:], "paper_mean", "paper_std", "paper_source", "diff"):
        cells[column] = float("nan")
    # The paper-scale campaign so far: one cell of 48 has its 5 seeds, the rest none.
    paper = cells.assign(scale="paper", n_seeds=float("nan"), verdict="no runs")
    first = (paper["task"] == "drawer-open-v3") & (paper["method"] == "ipl_awac") & (paper["query_size"] == 500)
    paper.loc[first, ["n_seeds", "paper_stat_mean", "verdict"]] = [5, 88.0, "inconclusive"]
    for scale, table in (("quick", cells.assign(scale="quick", n_seeds=3, verdict="agrees")), ("paper", paper)):
        (tmp_path / f"results/{scale}").mkdir(parents=True)
        table.to_csv(tmp_path / f"results/{scale}/table6.csv", index=False)
    shutil.copytree(repo / "workflow/resources", tmp_path / "workflow/resources")
    render_site(tmp_path, config, repo / "workflow/templates", tmp_path / "site", tmp_path / "workflow/resources/discrepancies.yaml")
    page = (tmp_path / "site/tables/table6.md").read_text()
    section = page.split("## At the paper scale so far")[1].split("\n## ")[0]
    assert "(1 of 48;" in section and "0 agree, 1 inconclusive, 0 differ" in section
    assert section.count("<tr data-cell=") == 1 and 'data-cell="drawer-open-v3|ipl_awac|2x64|500"' in section
    assert "### drawer-open-v3 (paper scale)\n\n1 of 12 cells: 0 agree, 1 inconclusive, 0 differ.\n" in section
    assert "### button-press-v3" not in section
    # The quick scale's own cells are still the page's main table.
    assert "Scale: quick" in page
    # The home page's "Does it reproduce?" names the campaign's progress beside the quick verdicts.
    home = (tmp_path / "site/index.md").read_text()
    assert ("**[Table 6](tables/table6.md) at the paper scale, so far** (1 of 48 cells have their runs: "
            "drawer-open-v3): 0 agree, 1 inconclusive, 0 differ.\n") in home
    assert page.split("## At the paper scale so far")[1].count('<table class="ipl-table cells" data-table="table6">') == 4


# ------------------------------------------------------------------------------------------------
# The benchmark track without its data (fast, no DAG)


def _benchmark_site(tmp_path, resources):
    import yaml

    from ipl.site.render import render_site

    repo = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    config["benchmark"]["resources"] = str(resources)
    config["scale"] = "smoke"  # 2 seeds: the pages are the same, the plans expand faster
    shutil.copytree(repo / "workflow/resources", tmp_path / "workflow/resources", dirs_exist_ok=True)
    pages = render_site(tmp_path, config, repo / "workflow/templates", tmp_path / "site",
                        tmp_path / "workflow/resources/discrepancies.yaml")
    return config, pages


def test_provenance_page_shows_the_benchmarks_targets_and_profile(tmp_path):
    import json

    update = {"method": "ipl_awac", "arch": "2x64", "members": 5, "naive_ms_per_seed_step": 3.9,
              "ensemble_ms_per_seed_step": 1.7, "ensemble_bf16_ms_per_seed_step": 1.7, "speedup": 2.3,
              "bf16_speedup_vs_fp32_ensemble": 1.0, "fraction_of_fp32_matmul_rate": {"fp32": 0.6},
              "fraction_of_bf16_matmul_rate": {"bf16": 0.1}}
    groups = {"matmul": 0.27, "dtype_casts_and_copies": 0.2, "relu_forward_backward": 0.14, "adam_step": 0.3,
              "other": 0.09}
    bench = {"measured_utc": "2026-12-15T08:00:00+00:00", "default_precision": "fp32",
             "machine": {"platform": "Linux", "cpu_count": 2, "load_average_at_end": [1.0, 1.0, 1.0]},
             "members": {"paper_jobs": 5}, "updates": [update], "memory": {"job": "one job", "peak_rss_mb": 700},
             "evaluation": {}, "projected_paper_scale": {},
             "targets": {"table6_paper_cpu_hours": {"target": "≤ 16", "measured": 44.8, "met": False,
                                                    "missed_by_factor": 2.8},
                         "peak_rss_mb": {"target": "≤ 1024", "measured": 699.0, "met": True, "missed_by_factor": 1.0}},
             "profile": [{"method": "ipl_iql", "arch": "3x256", "members": 5, "precision": "bf16",
                          "fraction_by_group": groups, "top_ops": [{"op": "aten::bmm", "fraction": 0.19}]}]}
    (tmp_path / "results/bench").mkdir(parents=True)
    (tmp_path / "results/bench/bench.json").write_text(json.dumps(bench))
    _benchmark_site(tmp_path, tmp_path / "no_resources")
    page = (tmp_path / "site/provenance.md").read_text()
    targets = page.split('id="bench-targets"')[1].split("</table>")[0]
    assert "<td>table6_paper_cpu_hours</td>" in targets and "missed by 2.80×" in targets
    assert '<tr><td>peak_rss_mb</td><td class="num">≤ 1024</td><td class="num">699.00</td><td>met</td></tr>' in targets
    profile = page.split('id="bench-profile"')[1].split("</table>")[0]
    assert "<td>ipl_iql</td><td>3x256</td><td>bf16</td>" in profile
    assert ">27%<" in profile and ">30%<" in profile and "aten::bmm 19%" in profile
    assert "its CPU's family and model were not recorded then" in page  # a bench.json from before it did
    bench["machine"].update(cpu_model="AMD EPYC", cpu_family="25", cpu_model_number="1", cpu_vector="avx2")
    (tmp_path / "results/bench/bench.json").write_text(json.dumps(bench))
    _benchmark_site(tmp_path, tmp_path / "no_resources")
    page = (tmp_path / "site/provenance.md").read_text()
    assert "on Linux, AMD EPYC (Zen 3), family 25 model 1, avx2, 2 CPUs, one torch thread" in page


def test_benchmark_artifacts_say_their_data_was_not_available(tmp_path):
    from ipl.plan import experiment_external_files, missing_external_files

    resources = tmp_path / "empty_resources"
    resources.mkdir()
    # One label file is present: it is not listed as missing.
    import yaml

    config = yaml.safe_load((Path(__file__).resolve().parents[1] / "config/config.yaml").read_text())
    present = experiment_external_files(config, "fig3")[1]
    (resources / present).parent.mkdir(parents=True)
    (resources / present).write_bytes(b"labels")
    config, pages = _benchmark_site(tmp_path, resources)
    assert {"tables/table1.md", "figures/fig3.md", "figures/fig4.md", "figures/fig6.md",
            "figures/fig6_metaworld.md"} <= set(pages)
    missing = {e: missing_external_files(config, e) for e in ("fig3", "fig4")}
    assert present not in missing["fig3"] and len(missing["fig3"]) == 7 and len(missing["fig4"]) == 8

    home = (tmp_path / "site/index.md").read_text()
    for artifact in ("table1", "fig3", "fig4", "fig6"):
        row = home.split(f'<tr data-artifact="{artifact}">')[1].split("</tr>")[0]
        assert "not yet" in row and "data not available to the machine that built this site" in row, artifact
        assert f"snakemake --cores 2 results/{'table1.csv' if artifact == 'table1' else artifact + '.png'}" in row
    fig3_row = home.split('<tr data-artifact="fig3">')[1].split("</tr>")[0]
    assert all(f"<code>{f}</code>" in fig3_row for f in missing["fig3"]) and present not in fig3_row
    assert "7 of 8 external files missing" in fig3_row
    # Figure 6's MetaWorld panels need no external file.
    assert "data not available" not in home.split('<tr data-artifact="fig6_metaworld">')[1].split("</tr>")[0]

    page = (tmp_path / "site/figures/fig3.md").read_text()
    assert "Data not available to the machine that built this site" in page
    listed = re.findall(r'data-missing-file="([^"]+)"', page)
    assert listed == missing["fig3"]
    assert "snakemake --cores 2 results/fig3.png" in page
    # Where each file comes from: the URL registry (ipl/data/external_files.yaml), when it has the file.
    from ipl.site.render import load_external_registry

    registry = load_external_registry(tmp_path)
    for relpath in missing["fig3"]:
        if registry.get(relpath, {}).get("url"):
            assert registry[relpath]["url"] in page, relpath
    # Today's environment versions, on the figure pages and on the paper-versus-official-code page.
    assert "Hopper-v5" in page and "Walker2d-v5" in page and "Hopper-v3" in page
    assert "robosuite 1.5" in (tmp_path / "site/figures/fig4.md").read_text()
    official = (tmp_path / "site/official-code.md").read_text()
    assert 'data-discrepancy="env-d4rl"' in official and 'data-discrepancy="env-robomimic"' in official
    assert "offline_study" in official and "MuJoCo 3" in official
    table1 = (tmp_path / "site/tables/table1.md").read_text()
    assert "Data not available" in table1 and "results/table1_d4rl.csv" in table1


def test_table1_page_from_one_benchmark_part(tmp_path):
    from ipl.analysis import curves, tables
    from ipl.site.render import ARTIFACT_BY_ID, Evidence, artifact_status

    records = []
    for method, scores in (("ipl_iql", [10.0, 40.0, 60.0]), ("mr_iql", [5.0, 20.0, 30.0]), ("oracle_iql", [50, 80, 90])):
        for seed in (1, 2):
            path = tmp_path / "runs" / method / f"seed{seed}" / "curve.csv"
            path.parent.mkdir(parents=True)
            pd.DataFrame({"step": [0, 20, 40], "success_rate": [""] * 3, "episode_return": [1.0, 2.0, 3.0],
                          "normalised_score": scores}).to_csv(path, index=False)
            records.append({"experiment": "fig3", "suite": "d4rl", "task": "hopper-medium-replay-v2",
                            "method": method, "arch": "2x256", "query_size": 500, "seed": seed, "scale": "smoke",
                            "path": str(path)})
    part = tables.table1(curves.load_curves(records), benchmarks=("d4rl",))
    (tmp_path / "results/smoke").mkdir(parents=True)
    part.to_csv(tmp_path / "results/smoke/table1_d4rl.csv", index=False)
    resources = tmp_path / "resources"
    resources.mkdir()
    config, _ = _benchmark_site(tmp_path, resources)
    status = artifact_status(tmp_path, config, Evidence(tmp_path, config), ARTIFACT_BY_ID["table1"])
    assert status["state"] == "partial" and status["parts"] == ["results/smoke/table1_d4rl.csv"]
    assert status["scale"] == "smoke"
    page = (tmp_path / "site/tables/table1.md").read_text()
    cells = {}
    for row in re.findall(r'<tr data-cell="([^"]+)">(.*?)</tr>', page, re.S):
        cells[row[0]] = row[1]
    assert len(cells) == 9  # 4 D4RL datasets x (IPL, MR) from the paper grid, plus the oracle reference
    ipl = cells["hopper-medium-replay-v2|ipl_iql|2x256|500"]
    # Last 3 evaluations of each seed: (10 + 40 + 60) / 3 = 36.7 on both seeds.
    assert '<td class="num ours">36.7 ± 0.0' in ipl and '<td class="num paper"><span class="missing">missing</span>' in ipl
    assert "no paper value" in ipl
    assert '<td class="num paper">—</td>' in cells["hopper-medium-replay-v2|oracle_iql|2x256|500"]
    assert "Part of the table" in page and "table1_d4rl.csv" in page


# ------------------------------------------------------------------------------------------------
# Regenerated data beside the authors' released files (fast, no DAG)

NAN = float("nan")
# Student t quantiles for the hand-worked intervals below: t(0.975, 4) and t(0.975, 8).
T4, T8 = 2.776445, 2.306004


def _source_table(cells) -> pd.DataFrame:
    """A Table 6 CSV as the pipeline writes it, from (task, method, arch, queries, seeds, mean, std) cells."""
    from ipl.analysis.stats import CELL_STAT_COLUMNS

    table = pd.DataFrame([{"task": t, "method": m, "arch": a, "query_size": q, "scale": "smoke", "n_seeds": n,
                           "paper_stat_mean": mean, "paper_stat_std": std, "paper_mean": 70.0, "paper_std": 5.0,
                           "paper_source": "test", "verdict": "inconclusive"} for t, m, a, q, n, mean, std in cells])
    for column in (*CELL_STAT_COLUMNS, "diff"):
        if column not in table:
            table[column] = NAN
    return table


# Hand-worked, 5 seeds each side (standard error std / √4): 80 ± 4 vs 82 ± 4 -> d = 2, Welch df 8,
# 95% interval 2 ± T8·√8 = [−4.52, 8.52] holds 0, |d| ≤ 10, each side ±T4·2 = ±5.55 -> the same.
# 90 ± 2 vs 20 ± 2 -> d = −70, interval −70 ± T8·√2 = [−73.26, −66.74] excludes 0 -> differs.
SAME_CELL = ("button-press-v3", "ipl_awac", "2x64", 500)
DIFFERS_CELL = ("button-press-v3", "mr_iql", "2x64", 500)
ONLY_REGENERATED = ("button-press-v3", "mr_iql", "2x35", 500)
ONLY_OFFICIAL = ("drawer-open-v3", "mr_iql", "2x35", 500)
REGENERATED = [(*SAME_CELL, 5, 80.0, 4.0), (*DIFFERS_CELL, 5, 90.0, 2.0), (*ONLY_REGENERATED, 3, 10.0, 1.0)]
OFFICIAL = [(*SAME_CELL, 5, 82.0, 4.0), (*DIFFERS_CELL, 5, 20.0, 2.0), (*ONLY_REGENERATED, 0, NAN, NAN),
            (*ONLY_OFFICIAL, 5, 40.0, 2.0)]


def test_side_by_side_rows_compare_the_cells_in_both_sources_and_list_the_others_as_missing():
    from ipl.site.data_sources import NO_OFFICIAL, NO_REGENERATED, SAME, side_by_side_rows

    regenerated = _source_table(REGENERATED + [("sweep-into-v3", "mr_iql", "2x35", 500, 3, 50.0, 40.0),
                                               ("sweep-into-v3", "mr_iql", "2x35", 1000, 1, 60.0, 0.0)])
    official = _source_table(OFFICIAL + [("sweep-into-v3", "mr_iql", "2x35", 500, 3, 55.0, 40.0),
                                         ("sweep-into-v3", "mr_iql", "2x35", 1000, 5, 62.0, 2.0)])
    official["query_size"] = official["query_size"].astype(float)  # as a CSV with a missing value reads
    rows = {tuple(r[k] for k in ("task", "method", "arch", "query_size")): r
            for r in side_by_side_rows(regenerated, official)}
    assert list(rows) == [SAME_CELL, DIFFERS_CELL, ONLY_REGENERATED, ("sweep-into-v3", "mr_iql", "2x35", 500),
                          ("sweep-into-v3", "mr_iql", "2x35", 1000), ONLY_OFFICIAL]

    same = rows[SAME_CELL]
    assert same["comparison"] == SAME and same["diff"] == pytest.approx(2.0)
    assert (same["diff_ci_low"], same["diff_ci_high"]) == pytest.approx((2 - T8 * 8**0.5, 2 + T8 * 8**0.5), abs=1e-4)
    assert (same["regenerated"]["low"], same["regenerated"]["high"]) == pytest.approx((80 - 2 * T4, 80 + 2 * T4), abs=1e-4)
    assert (same["official"]["low"], same["official"]["high"]) == pytest.approx((82 - 2 * T4, 82 + 2 * T4), abs=1e-4)
    assert (same["paper_mean"], same["paper_std"]) == (70.0, 5.0)

    differs = rows[DIFFERS_CELL]
    assert differs["comparison"] == "differs" and differs["diff"] == pytest.approx(-70.0)
    assert (differs["diff_ci_low"], differs["diff_ci_high"]) == pytest.approx((-70 - T8 * 2**0.5, -70 + T8 * 2**0.5), abs=1e-4)

    # 3 seeds spread by 40 points: a 5-point gap says nothing either way.
    assert rows[("sweep-into-v3", "mr_iql", "2x35", 500)]["comparison"] == "inconclusive"
    # One regenerated seed has no interval: not "the same", even beside a tight official-data cell.
    one_seed = rows[("sweep-into-v3", "mr_iql", "2x35", 1000)]
    assert one_seed["comparison"] == "inconclusive" and one_seed["regenerated"]["low"] is None

    # A cell with runs in one source only: the other side is missing, nothing is compared or guessed.
    alone = rows[ONLY_REGENERATED]
    assert alone["comparison"] == NO_OFFICIAL and alone["official"] is None and alone["diff"] is None
    assert alone["regenerated"]["mean"] == 10.0 and alone["regenerated"]["n_seeds"] == 3
    released = rows[ONLY_OFFICIAL]
    assert released["comparison"] == NO_REGENERATED and released["regenerated"] is None
    assert released["official"]["mean"] == 40.0


def test_table6_page_shows_both_data_sources_side_by_side_only_with_an_official_data_table(tmp_path):
    resources = tmp_path / "resources"
    resources.mkdir()
    (tmp_path / "results/smoke").mkdir(parents=True)
    _source_table(REGENERATED).to_csv(tmp_path / "results/smoke/table6.csv", index=False)
    heading = "## Regenerated data (MetaWorld v3) beside the authors' released files (v2)"

    _benchmark_site(tmp_path, resources)
    page = (tmp_path / "site/tables/table6.md").read_text()
    assert "data-cell=" in page and heading not in page and "data-source-cell" not in page

    (tmp_path / "results/smoke/official-data").mkdir()
    _source_table(OFFICIAL).to_csv(tmp_path / "results/smoke/official-data/table6.csv", index=False)
    _benchmark_site(tmp_path, resources)
    page = (tmp_path / "site/tables/table6.md").read_text()
    assert heading in page
    section = page.split(heading)[1]
    cells = {cell: dict(re.findall(r'<td class="([^"]+)">(.*?)</td>', row))
             for cell, row in re.findall(r'<tr data-source-cell="([^"]+)">(.*?)</tr>', section, re.S)}
    assert list(cells) == ["|".join(map(str, c)) for c in (SAME_CELL, DIFFERS_CELL, ONLY_REGENERATED, ONLY_OFFICIAL)]
    small = '<span class="ipl-small">'
    same = cells["button-press-v3|ipl_awac|2x64|500"]
    assert same["num regenerated"] == f"80.0 {small}[74.4, 85.6]</span> {small}5 seeds</span>"
    assert same["num official"] == f"82.0 {small}[76.4, 87.6]</span> {small}5 seeds</span>"
    assert same["num paper"] == "70.0 ± 5.0"
    assert same["comparison"] == '<span class="verdict-same-within-seed-noise">same within seed noise</span>'
    differs = cells["button-press-v3|mr_iql|2x64|500"]
    assert differs["comparison"] == '<span class="verdict-differs">differs</span>'
    assert differs["num official"] == f"20.0 {small}[17.2, 22.8]</span> {small}5 seeds</span>"
    assert differs["num"] == f"-70.0 {small}[-73.3, -66.7]</span>"  # official − regenerated, Welch interval
    # Cells in one source only: the site's missing marker on the other side.
    missing = '<span class="missing">missing</span>'
    assert cells["button-press-v3|mr_iql|2x35|500"]["num official"] == missing
    assert "no official-data runs" in cells["button-press-v3|mr_iql|2x35|500"]["comparison"]
    assert cells["drawer-open-v3|mr_iql|2x35|500"]["num regenerated"] == missing
    assert "no regenerated runs" in cells["drawer-open-v3|mr_iql|2x35|500"]["comparison"]
    # What the two sources are, how they are compared, and how to make the released-files table.
    assert "MetaWorld v2" in section and "MetaWorld v3 environments either way" in section
    assert "How the two data sources are compared" in section and "Welch" in section
    assert "snakemake --cores 2 results/table6.csv --config scale=smoke data_source=official" in section
    assert "python -m ipl fetch --allow-unpinned metaworld_official/{button-press,drawer-open,sweep-into,plate-slide}" \
           "-v2_10000.npz" in section
    assert f"{resources}/metaworld_official/<task>-v2_10000.npz" in section
    # Table 2 has no official-data table: no such section.
    assert heading not in (tmp_path / "site/tables/table2.md").read_text()

    # Only the released-files table (as after `--config data_source=official` alone): every cell is
    # missing on the regenerated side.
    (tmp_path / "results/smoke/table6.csv").unlink()
    _benchmark_site(tmp_path, resources)
    section = (tmp_path / "site/tables/table6.md").read_text().split(heading)[1]
    assert "(not made yet: every cell is missing on that side)" in section
    assert re.findall(r'<tr data-source-cell="([^"]+)">', section) == [
        "|".join(map(str, c)) for c in (SAME_CELL, DIFFERS_CELL, ONLY_OFFICIAL)]
    assert section.count(f'<td class="num regenerated">{missing}</td>') == 3


# ------------------------------------------------------------------------------------------------
# The published quick results (committed under results/quick/): pictures, verdicts, states (fast, no DAG)


@pytest.fixture(scope="module")
def published_quick(tmp_path_factory):
    """The site's page sources rendered from the repository's own results at the quick scale."""
    import yaml

    from ipl.site.render import render_site

    repo = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    config["scale"] = "quick"
    out = tmp_path_factory.mktemp("published") / "site"
    render_site(repo, config, repo / "workflow/templates", out, repo / "workflow/resources/discrepancies.yaml")
    return repo, out


def _table6_scale(repo: Path) -> str:
    """The scale the site shows Table 6 at: the paper's once every cell has its 5 runs (the best scale
    whose runs are all finished), else quick."""
    paper = repo / "results/paper/table6.csv"
    if paper.is_file() and (pd.read_csv(paper)["n_seeds"] == 5).all():
        return "paper"
    return "quick"


def _figures(markdown: str) -> dict[str, tuple[str, str]]:
    """data-picture id -> (alt text, caption) of every picture on a page."""
    found = re.findall(r'<figure class="ipl-picture" data-picture="([^"]+)">\s*<a href="[^"]+"><img src="([^"]+)" '
                       r'alt="([^"]*)"></a>\s*<figcaption>(.*?)</figcaption>', markdown, re.S)
    return {picture: (alt, caption) for picture, _src, alt, caption in found}


def test_published_home_and_table6_pages_carry_their_pictures(published_quick):
    repo, out = published_quick
    scale = _table6_scale(repo)
    if not (repo / f"results/{scale}/paper_vs_ours.png").is_file():
        pytest.skip(f"the {scale} pictures are not drawn in this checkout (snakemake pictures --config scale={scale})")
    home = (out / "index.md").read_text()
    pictures = _figures(home)
    assert "paper_vs_ours" in pictures
    alt, caption = pictures["paper_vs_ours"]
    assert "Paper versus ours" in alt
    assert f"snakemake --cores 2 results/{scale}/paper_vs_ours.png --config scale={scale}" in caption
    table6 = _figures((out / "tables/table6.md").read_text())
    assert {"paper_vs_ours", "table6_curves"} <= set(table6)
    assert all(alt for alt, _ in table6.values())
    for picture in ("paper_vs_ours", "table6_curves"):
        copied = out / f"assets/figures/{picture}.png"
        assert copied.read_bytes() == (repo / f"results/{scale}/{picture}.png").read_bytes()


def test_published_verdict_counts_and_states(published_quick):
    repo, out = published_quick
    scale = _table6_scale(repo)
    verdicts = pd.read_csv(repo / f"results/{scale}/table6.csv")["verdict"].value_counts()
    counts = f"{scale}: {verdicts.get('agrees', 0)} agree, {verdicts.get('inconclusive', 0)} inconclusive, " \
             f"{verdicts.get('differs', 0)} differ"
    home = (out / "index.md").read_text()
    assert counts in home
    row = home.split('<tr data-artifact="table6">')[1].split("</tr>")[0]
    assert f"{scale} scale" in row and "reproduced" not in row
    # "Reproduced" needs the paper's protocol and every cell agreeing: no published table has that.
    assert not re.search(r'class="state-reproduced"', home)
    # Every table page states the verdict rule; an empty one shows no green protocol box.
    for page in ("tables/table6.md", "tables/table2.md"):
        assert "How a cell's verdict is decided" in (out / page).read_text() and "Welch" in (out / page).read_text()
    table2 = (out / "tables/table2.md").read_text()
    if (repo / "results/paper/table2.csv").is_file():
        # Part of Table 2 at the paper's protocol: the page says so, and how much of it there is.
        assert '!!! success "Scale: paper"' in table2
        runs = len(pd.read_csv(repo / "results/paper/curves/table2.csv").groupby(["task", "method", "query_size", "seed"]))
        assert f"**Runs**: {runs} finished of 200 planned" in table2
    elif not (repo / "results/quick/table2.csv").is_file():
        assert "follows the paper's protocol" not in table2 and "!!! success" not in table2


def test_published_lambda_sweep_is_drawn_alone(published_quick):
    repo, out = published_quick
    if not (repo / "results/quick/fig6_metaworld_available.png").is_file():
        pytest.skip("the quick pictures are not drawn in this checkout")
    page = (out / "figures/fig6_metaworld.md").read_text()
    pictures = _figures(page)
    assert "fig6_metaworld_available" in pictures and "Partial" in pictures["fig6_metaworld_available"][1]
    assert "Partial: drawn from the runs that exist" in page
    home = (out / "index.md").read_text()
    assert "partial" in home.split('<tr data-artifact="fig6_metaworld">')[1].split("</tr>")[0]


def test_published_figure_page_shows_its_findings_and_the_last_quarter(published_quick):
    """Figure pages carry "What we found" from findings.yaml too, and the λ table its last-quarter column."""
    repo, out = published_quick
    page = (out / "figures/fig6_metaworld.md").read_text()
    assert "## What we found" in page and 'data-finding="drawer-open-ipl-lambda-paper"' in page
    assert "From `results/paper/fig6_lambda.csv`" in page
    if (repo / "results/quick/fig6_lambda.csv").is_file():
        table = page.split('data-table="fig6_lambda"')[1].split("</table>")[0]
        assert "<th>Last quarter</th>" in table
    # A page without findings has no empty section.
    assert "What we found" not in (out / "figures/fig3.md").read_text()
    # An ablation table not made yet is named with the command that makes it at the page's scale.
    for name in ("fig6_lambda", "fig6_reward_steps"):
        if not (repo / f"results/paper/{name}.csv").is_file():
            assert f"`snakemake --cores 2 results/{name}.csv --config scale=paper`" in page


def test_published_cost_by_cpu_counts_jobs_of_scales_no_page_shows(published_quick):
    """The precision check's page shows the quick scale; its paper-scale bf16 jobs cost too and are listed."""
    repo, out = published_quick
    if not (repo / "results/paper/precision_check.csv").is_file():
        pytest.skip("no paper-scale precision check in this checkout")
    table = (out / "provenance.md").read_text().split('id="cost-by-cpu"')[1].split("</table>")[0]
    assert re.search(r"<tr><td>paper</td><td>[^<]*3x256</td><td>bf16</td>", table)
    jobs = pd.read_csv(out / "assets/downloads/jobs.csv")
    assert ((jobs["scale"] == "paper") & (jobs["precision"] == "bf16") & jobs["artifacts"].str.contains("precision")).any()
    assert not jobs["job"].duplicated().any()


def test_published_precision_intervals_stay_within_the_success_rate_range(published_quick):
    """Three seeds' t-interval of a success rate reaches past 0 and 100 (the CSV keeps it); the page clips it."""
    repo, out = published_quick
    table = pd.read_csv(repo / "results/quick/precision_check.csv")
    assert (table["fp32_ci_low"] < 0).any() and (table["fp32_ci_high"] > 100).any()  # what there is to clip
    page = (out / "checks/precision.md").read_text()
    bounds = [float(v) for pair in re.findall(r"\[(-?[\d.]+), (-?[\d.]+)\] @", page) for v in pair]
    assert bounds and min(bounds) >= 0 and max(bounds) <= 100


def test_published_findings_tables_escape_their_cells(published_quick):
    """A finding's data file may hold '<' or '&' (a threshold, a formula): the page escapes them."""
    _repo, out = published_quick
    page = (out / "tables/table6.md").read_text()
    table = page[page.index('data-finding="metaworld-v2-v3"'):].split("</table>")[0]
    assert "x-y &lt;= 0.05" in table and "x-y <= 0.05" not in table


def test_provenance_page_names_the_cpu_each_run_trained_on(tmp_path):
    """Runs record their CPU's family, model and vector unit; older runs without them say so."""
    import json

    cpu = {"cpu_model": "AMD EPYC", "cpu_family": "25", "cpu_model_number": "17", "cpu_vector": "avx512"}
    for seed, machine in ((1, {"platform": "Linux-a", "cpu_count": 2, **cpu}), (2, {"platform": "Linux-b", "cpu_count": 2})):
        run = tmp_path / f"results/runs/smoke/drawer-open-v3/ipl_awac-2x64/paper/default/q500/seed{seed}"
        run.mkdir(parents=True)
        (run / "meta.json").write_text(json.dumps({"host": "vm", "threads": 1, "machine": machine}))
        (run / "curve.csv").write_text("step,success_rate\n0,0.0\n")
    _benchmark_site(tmp_path, tmp_path / "no_resources")
    machines = (tmp_path / "site/provenance.md").read_text().split('id="machines"')[1].split("</table>")[0]
    assert "<td>Linux-a</td><td>—</td><td>AMD EPYC, family 25, model 17, avx512</td>" in machines
    assert "<td>Linux-b</td><td>—</td><td>— (not recorded before this field)</td>" in machines


def test_cost_is_read_from_the_jobs_that_trained_the_runs_and_grouped_by_cpu(tmp_path):
    """Figure 6 trains one run per job (`--config group_size=1`) while the scale groups 5: the site
    finds each run's own benchmark file through its meta.json's ensemble size, and the provenance
    page and jobs.csv say which CPU each job ran on; a resumed job counts towards the rate only."""
    import json

    import yaml

    from ipl.plan import plan_jobs
    from ipl.site.provenance import cost_by_cpu, write_job_index
    from ipl.site.render import ARTIFACT_BY_ID, Evidence, artifact_status, render_site

    repo = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((repo / "config/config.yaml").read_text())
    config["scale"] = "paper"
    single = plan_jobs({**config, "group_size": 1}, "paper")
    lam2 = [j for j in single if j.runs[0].method == "ipl_iql" and "lam2" in j.runs[0].run_dir
            and j.runs[0].query_size == 500][:2]
    assert len(lam2) == 2 and all(len(j.runs) == 1 for j in lam2)
    cpu = {"cpu_model": "Intel Xeon", "cpu_family": "6", "cpu_model_number": "106", "cpu_vector": "avx512"}
    # Job 0 ran whole: 200k steps in 8,000 s (25 steps/s); job 1 resumed at step 100k: 100k in 2,000 s.
    for job, wall, cpu_time, resumed in ((lam2[0], 8000.0, 15000.0, None), (lam2[1], 2000.0, 3900.0, 100000)):
        folder = tmp_path / job.runs[0].run_dir
        folder.mkdir(parents=True)
        (folder / "curve.csv").write_text("step,success_rate\n0,0.0\n")
        (folder / "meta.json").write_text(json.dumps({
            "steps": 200000, "threads": 2, "ensemble_members": 1, "resumed_from_step": resumed,
            "machine": cpu, "dataset": job.dataset, "finished_utc": "2026-12-22T10:00:00+00:00"}))
        bench = tmp_path / f"results/benchmarks/paper/train/{job.name}.tsv"
        bench.parent.mkdir(parents=True, exist_ok=True)
        bench.write_text(f"s\th:m:s\tmax_rss\tcpu_time\n{wall}\t0:00:00\t700.0\t{cpu_time}\n")

    status = artifact_status(tmp_path, config, Evidence(tmp_path, config), ARTIFACT_BY_ID["fig6_metaworld"])
    assert status["cost"]["jobs"] == status["cost"]["jobs_measured"] == 2
    assert status["cost"]["cpu_seconds"] == 18900.0
    rows = cost_by_cpu([status])
    assert len(rows) == 1
    row = rows[0]
    assert (row["method"], row["arch"], row["runs"], row["threads"]) == ("ipl_iql", "3x256", 1, 2)
    assert row["cpu"] == "Intel Xeon (Ice Lake server), family 6 model 106, avx512"
    assert (row["jobs"], row["whole"]) == (2, 1)
    assert row["steps_per_second"] == (25.0, 50.0)  # 200k / 8,000 s whole; 100k / 2,000 s after resuming
    assert row["wall_seconds"] == (8000.0, 8000.0) and row["cpu_seconds"] == (15000.0, 15000.0)

    write_job_index(tmp_path / "jobs.csv", [status])
    jobs = pd.read_csv(tmp_path / "jobs.csv").set_index("job")
    assert jobs.loc[lam2[1].name, "resumed_from_step"] == 100000
    assert (jobs["cpu_model_number"] == 106).all() and (jobs["threads"] == 2).all()

    shutil.copytree(repo / "workflow/resources", tmp_path / "workflow/resources")
    render_site(tmp_path, config, repo / "workflow/templates", tmp_path / "site",
                tmp_path / "workflow/resources/discrepancies.yaml")
    table = (tmp_path / "site/provenance.md").read_text().split('id="cost-by-cpu"')[1].split("</table>")[0]
    assert ("<td>Intel Xeon (Ice Lake server), family 6 model 106, avx512</td><td class=\"num\">2 (1)</td>"
            "<td class=\"num\">25 – 50</td><td class=\"num\">2 h 13 min</td><td class=\"num\">4.17</td>") in table
