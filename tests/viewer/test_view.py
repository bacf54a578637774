"""Drives Debian's chromium with Playwright against two running Eyrie servers (tests/viewer.sh
starts them): one open, one with a token. Prints one line per check, then "N passed, M failed".

Open server: a finished arm job's page loads without console errors, draws a non-blank 3D view
(pixel spread of the canvas screenshot), the slider changes the drawn pixels, the
closest-approach marker is there and sits where the scene says, and a failed job's page names the
colliding pair from the job's `details.pair`. The index lists both jobs.
Token server: the page without a token shows the prompt and no data, the data routes answer 401
without it, and with the token typed in, the page draws the job.
"""

import json
import os
import statistics
import sys
import time
import urllib.error
import urllib.request

from playwright.sync_api import sync_playwright

from png import grey_levels

OPEN = os.environ["VIEWER_OPEN_URL"]
LOCKED = os.environ["VIEWER_TOKEN_URL"]
TOKEN = os.environ["VIEWER_TOKEN"]
OUT = os.environ.get("VIEWER_OUT", "target/viewer-test")
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run"]

PASSED = 0
FAILED = 0


def check(name, ok, detail=""):
    global PASSED, FAILED
    if ok:
        PASSED += 1
        print(f"ok    {name}")
    else:
        FAILED += 1
        print(f"FAIL  {name}: {detail}")


def call(base, method, path, body=None, token=None):
    """One request: (status, JSON body or None)."""
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(base + path, data=data, method=method)
    if data is not None:
        request.add_header("Content-Type", "application/json")
    if token:
        request.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(request, timeout=120) as answer:
            return answer.status, json.loads(answer.read() or b"null")
    except urllib.error.HTTPError as e:
        text = e.read()
        try:
            return e.code, json.loads(text)
        except ValueError:
            return e.code, None


def wait_job(base, job_id, token=None):
    """The job once finished (at most 120 s)."""
    deadline = time.time() + 120
    while time.time() < deadline:
        _, job = call(base, "GET", f"/v1/jobs/{job_id}", token=token)
        if job["status"] in ("succeeded", "failed", "cancelled"):
            return job
        time.sleep(0.2)
    raise SystemExit(f"job {job_id} did not finish")


def scenario(name):
    with open("scenarios/arm.json") as f:
        return next(s for s in json.load(f)["scenarios"] if s["name"] == name)


def arm_job(base, token=None):
    """A finished arm job among a sphere and a box (the arm scenario a0, a table added)."""
    s = scenario("a0")
    table = {"id": "table", "shape": "box", "size": [900.0, 900.0, 20.0],
             "pose": {"position": [0.0, 0.0, -120.0], "quaternion": [0.0, 0.0, 0.0, 1.0]}}
    body = {"mode": "arm", "start": {"joints": s["start_joints"]}, "goal": {"joints": s["goal_joints"]},
            "obstacles": s["obstacles"] + [table], "seed": 7}
    status, accepted = call(base, "POST", "/v1/jobs", body, token)
    assert status == 202, (status, accepted)
    return wait_job(base, accepted["id"], token)


def failed_job(base):
    """A job whose goal puts the elbow inside a sphere: it fails with `details.pair`."""
    s = scenario("a0")
    _, fk = call(base, "POST", "/v1/kinematics/fk", {"joints": s["goal_joints"]})
    elbow = fk["frames"][2]["position"]
    blocker = {"id": "blocker", "center": elbow, "radius": 40.0}
    body = {"mode": "arm", "start": {"joints": s["start_joints"]}, "goal": {"joints": s["goal_joints"]},
            "obstacles": s["obstacles"] + [blocker], "seed": 7}
    status, accepted = call(base, "POST", "/v1/jobs", body)
    assert status == 202, (status, accepted)
    return wait_job(base, accepted["id"])


def canvas_png(page):
    return page.locator("#scene").screenshot()


def spread(png):
    """Standard deviation of the grey levels of a PNG (0 for a blank image)."""
    return statistics.pstdev(grey_levels(png))


def changed_share(a, b):
    """Share of pixels whose grey level differs by more than 8 between two PNGs of one size."""
    x, y = grey_levels(a), grey_levels(b)
    if len(x) != len(y):
        return 1.0
    return sum(1 for p, q in zip(x, y) if abs(p - q) > 8) / len(x)


def open_page(browser, url, errors):
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.on("console", lambda m: m.type == "error" and errors.append(m.text))
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    return context, page


def open_checks(browser):
    job = arm_job(OPEN)
    check("the arm job succeeded", job["status"] == "succeeded", json.dumps(job.get("error")))
    failed = failed_job(OPEN)
    pair = ((failed.get("error") or {}).get("details") or {}).get("pair")
    check("the blocked job failed with details.pair", failed["status"] == "failed" and pair is not None,
          json.dumps(failed.get("error")))
    status, scene = call(OPEN, "GET", f"/v1/jobs/{job['id']}/scene")
    check("the scene answers 200", status == 200, str(status))

    errors = []
    context, page = open_page(browser, f"{OPEN}/v1/jobs/{job['id']}/view", errors)
    page.wait_for_selector("body[data-ready=true]", timeout=60_000)
    page.wait_for_timeout(300)
    first = canvas_png(page)
    with open(f"{OUT}/arm-start.png", "wb") as f:
        f.write(first)
    check("the 3D view is not blank", spread(first) > 8.0, f"grey spread {spread(first):.2f}")
    frames = page.evaluate("window.eyrieViewer.scene.frames.length")
    check("the page has the trajectory's frames", frames == len(scene["frames"]) and frames > 2, str(frames))
    slider = page.locator("#time")
    slider.focus()
    page.keyboard.press("End")
    page.wait_for_timeout(300)
    last = canvas_png(page)
    with open(f"{OUT}/arm-end.png", "wb") as f:
        f.write(last)
    moved = changed_share(first, last)
    check("moving the slider changes the drawn pixels", moved > 0.002, f"{moved:.4%} of the pixels changed")
    check("the slider reached the last frame", slider.input_value() == str(frames - 1), slider.input_value())
    marker = page.evaluate("""() => {
        const m = window.eyrieViewer.markers.clearance;
        if (!m) return null;
        const c = window.eyrieViewer.scene.clearance;
        const dots = m.children.filter((o) => o.isMesh).map((o) => o.position.toArray());
        return { visible: m.visible, dots, point: c.point, other: c.other_point };
    }""")
    check("the closest-approach marker is in the scene", marker is not None and marker["visible"], json.dumps(marker))
    if marker:
        near = all(abs(a - b) < 1e-6 for a, b in zip(marker["dots"][0], marker["point"]))
        check("the marker sits at the scene's closest point", near, json.dumps(marker))
    info = page.locator("#clearance-info").inner_text()
    c = scene.get("clearance") or {}
    check("the closest approach is named", c.get("pair", ["?"])[0] in info and "Closest approach" in info, info)
    page.locator("#to-closest").click()
    page.wait_for_timeout(200)
    check("the closest-approach button goes to its frame", slider.input_value() == str(c.get("frame")),
          f"{slider.input_value()} vs {c.get('frame')}")
    page.locator("#play").click()
    page.wait_for_timeout(400)
    playing = page.locator("#play").inner_text()
    check("play starts the motion", playing == "Pause", playing)
    page.locator("#play").click()
    page.locator("#views button[data-view=iso]").click()
    slider.focus()
    page.keyboard.press("Home")
    page.wait_for_timeout(200)
    page.screenshot(path=f"{OUT}/arm-page.png", full_page=False)
    check("the arm page logged no console errors", not errors, "; ".join(errors))
    context.close()

    errors = []
    context, page = open_page(browser, f"{OPEN}/v1/jobs/{failed['id']}/view", errors)
    page.wait_for_selector("body[data-ready=true]", timeout=60_000)
    page.wait_for_timeout(300)
    box = page.locator("#error-box")
    text = box.inner_text() if box.is_visible() else ""
    named = pair is not None and all(name in text for name in pair)
    check("the failed job's page shows the colliding pair", named, f"{text!r} vs {pair}")
    lit = page.evaluate("window.eyrieViewer.highlighted")
    check("the colliding pair is highlighted in the scene", pair is not None and sorted(lit) == sorted(pair),
          f"{lit} vs {pair}")
    shot = canvas_png(page)
    check("the failed job's view is not blank", spread(shot) > 8.0, f"grey spread {spread(shot):.2f}")
    page.screenshot(path=f"{OUT}/failed-page.png")
    check("the failed page logged no console errors", not errors, "; ".join(errors))
    context.close()

    errors = []
    context, page = open_page(browser, f"{OPEN}/", errors)
    page.wait_for_selector("#jobs tbody tr", timeout=30_000)
    rows = page.locator("#jobs tbody tr").count()
    links = page.locator(f"#jobs a[href='/v1/jobs/{job['id']}/view']").count()
    check("the index lists the jobs with links to their pages", rows >= 2 and links == 1, f"{rows} rows, {links} links")
    page.locator(f"#jobs tr[data-job='{job['id']}'] button", has_text="path").click()
    page.wait_for_selector("#figure:not([hidden]) img[src^='blob:']", timeout=30_000)
    check("the index shows a job's figure", True)
    page.screenshot(path=f"{OUT}/index-page.png")
    check("the index logged no console errors", not errors, "; ".join(errors))
    context.close()


def token_checks(browser):
    job = arm_job(LOCKED, TOKEN)
    for path in (f"/v1/jobs/{job['id']}/scene", f"/v1/jobs/{job['id']}", "/v1/jobs"):
        status, body = call(LOCKED, "GET", path)
        check(f"GET {path} without the token is 401", status == 401 and body["error"]["code"] == "UNAUTHORIZED",
              str(status))
    with urllib.request.urlopen(f"{LOCKED}/v1/jobs/{job['id']}/view", timeout=30) as answer:
        policy = answer.headers.get("Content-Security-Policy", "")
        check("the page opens without the token, under a CSP of its own scripts only",
              answer.status == 200 and "script-src 'self'" in policy and "unsafe-inline" not in policy, policy)
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.goto(f"{LOCKED}/v1/jobs/{job['id']}/view")
    page.wait_for_selector("#token-prompt:not([hidden])", timeout=30_000)
    check("without the token the page shows the prompt", page.locator("#token-input").is_visible())
    check("without the token the page shows no data", page.locator("#main").is_hidden()
          and page.evaluate("window.eyrieViewer === undefined"))
    page.screenshot(path=f"{OUT}/token-prompt.png")
    page.fill("#token-input", "wrong")
    page.click("#token-form button")
    page.wait_for_timeout(500)
    refused = page.locator("#token-reason").inner_text()
    check("a wrong token is refused and asked again", "refused" in refused and page.locator("#main").is_hidden(), refused)
    page.fill("#token-input", TOKEN)
    page.click("#token-form button")
    page.wait_for_selector("body[data-ready=true]", timeout=60_000)
    stored = page.evaluate("sessionStorage.getItem('eyrie.token')")
    check("with the token the page draws the job and keeps it in sessionStorage",
          page.locator("#main").is_visible() and stored == TOKEN, str(stored))
    context.close()


def main():
    os.makedirs(OUT, exist_ok=True)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            open_checks(browser)
            token_checks(browser)
        finally:
            browser.close()
    print(f"{PASSED} passed, {FAILED} failed")
    return 1 if FAILED else 0


if __name__ == "__main__":
    sys.exit(main())
