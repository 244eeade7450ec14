//! The station in a real browser: headless Chromium driven over WebDriver (chromedriver).
//! The page loads; a mission started from the page updates the map; a gain slider changes
//! the gain the robot reports; "Stop" ends the mission; a manual drive by key presses moves
//! the robot; a page on another origin cannot open the station's WebSocket. A screenshot
//! of the station during the mission is saved to `target/station-screenshot.png`.
//!
//! Needs Debian's `chromium` and `chromium-driver` (`cargo xtask install-deps`); fails, and
//! says so, without them.

use fantoccini::actions::{InputSource, KeyAction, KeyActions};
use fantoccini::key::Key;
use fantoccini::{Client, ClientBuilder, Locator};
use labyrint_sim::goal::{Briefing, GoalMode, Rules};
use labyrint_sim::physics::Config;
use labyrint_station::guard::Guard;
use labyrint_station::hub::{Hub, StationMsg};
use labyrint_station::record::Recorder;
use labyrint_station::{link, server};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const CHROMIUM: &str = "/usr/bin/chromium";
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

fn target_dir() -> PathBuf {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    std::fs::create_dir_all(&dir).expect("target directory");
    // Chromium wants a plain absolute path for its profile.
    std::fs::canonicalize(&dir).expect("target directory")
}

/// Ends every Chromium process of the test's profile, however the test ends: chromedriver is
/// killed on drop, but the browser it started would live on after a failed test.
struct Browsers(PathBuf);

impl Drop for Browsers {
    fn drop(&mut self) {
        let _ = std::process::Command::new("pkill")
            .args(["-f", "--"])
            .arg(format!("--user-data-dir={}", self.0.display()))
            .status();
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

async fn js(c: &Client, script: &str) -> Value {
    c.execute(script, vec![]).await.expect(script)
}

/// Moves the page's sliders (id, value) as a user would: each set and its `input` event sent.
async fn slide(c: &Client, sliders: &[(&str, u32)]) {
    for (id, v) in sliders {
        js(
            c,
            &format!(
                "const s = document.getElementById('{id}'); s.value = {v}; \
                 s.dispatchEvent(new Event('input')); return true;"
            ),
        )
        .await;
    }
}

/// Clicks the page's element with id `id`.
async fn click(c: &Client, id: &str) {
    c.find(Locator::Id(id))
        .await
        .expect(id)
        .click()
        .await
        .expect(id);
}

/// Waits until `script` returns true, or fails after `secs` with `what`.
async fn wait_for(c: &Client, script: &str, secs: u64, what: &str) {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(secs) {
        if js(c, script).await == Value::Bool(true) {
            return;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    panic!("{what}: `{script}` not true after {secs} s");
}

/// A web server on another port (so another origin) whose page tries to drive the station at
/// `station`: it opens the station's WebSocket and, if that opens, starts a mission. The page
/// sets `window.outcome` to `"opened"` or `"refused"`.
async fn hostile_page(station: std::net::SocketAddr) -> std::net::SocketAddr {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let html = format!(
        "<!doctype html><title>hostile</title><script>\
         const ws = new WebSocket('ws://{station}/ws');\
         ws.onopen = () => {{ ws.send('\"StartMission\"'); window.outcome = 'opened'; }};\
         ws.onerror = () => {{ if (window.outcome === undefined) window.outcome = 'refused'; }};\
         </script>"
    );
    tokio::spawn(async move {
        while let Ok((mut s, _)) = listener.accept().await {
            let mut buf = [0u8; 4096];
            let _ = s.read(&mut buf).await;
            let head = format!(
                "HTTP/1.1 200 OK\r\nContent-Type: text/html\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                html.len()
            );
            let _ = s.write_all(head.as_bytes()).await;
            let _ = s.write_all(html.as_bytes()).await;
        }
    });
    addr
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn station_in_headless_chromium() {
    for tool in [CHROMIUM, CHROMEDRIVER] {
        assert!(
            Path::new(tool).exists(),
            "{tool} is missing: apt-get install -y chromium chromium-driver (or cargo xtask install-deps)"
        );
    }
    // The station, with a simulated robot on the built-in maze at four times real time.
    let maze = labyrint_maze::parse(
        "default.maze",
        include_str!("../../labyrint/mazes/default.maze"),
    )
    .expect("built-in maze");
    // Told its goal (`--goal known`): the page draws it from the start.
    let brief = Briefing::new(&maze, Some(GoalMode::Known), Rules::Seed).unwrap();
    let told_goal: Vec<u16> = brief
        .told_goal(&maze)
        .map(|(g, _)| g.cells().iter().map(|c| c.index() as u16).collect())
        .unwrap();
    let cfg = Config {
        brief,
        ..Config::default()
    };
    let link = link::simulated(maze, cfg, 4.0);
    let record = target_dir().join("station-browser-test.jsonl");
    let hub = Hub::new(Some(Recorder::create(&record, "browser test").unwrap()));
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let source = StationMsg::Source {
        name: "browser test".into(),
        replay: false,
        told_goal: told_goal.clone(),
    };
    let guard = Guard::new(addr, None).unwrap();
    tokio::spawn(server::serve(listener, link, hub, source, guard));

    // chromedriver on a free port.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let _driver = tokio::process::Command::new(CHROMEDRIVER)
        .arg(format!("--port={port}"))
        .arg("--log-path=/tmp/cd-test.log")
        .arg("--verbose")
        .kill_on_drop(true)
        .stdout(std::process::Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    let profile = target_dir().join(format!("chromium-profile-{}", std::process::id()));
    let _browsers = Browsers(profile.clone());
    let caps = json!({
        "goog:chromeOptions": {
            "binary": CHROMIUM,
            "args": [
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--no-first-run", "--disable-sync",
                "--window-size=1280,1100", format!("--user-data-dir={}", profile.display()),
            ]
        }
    });
    let caps = caps.as_object().unwrap().clone();
    // Wait until chromedriver listens, then open one session.
    let t = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "chromedriver does not listen"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let client: Result<Client, String> = ClientBuilder::native()
        .capabilities(caps)
        .connect(&format!("http://127.0.0.1:{port}"))
        .await
        .map_err(|e| e.to_string());
    let c = client.unwrap_or_else(|e| panic!("no WebDriver session with chromedriver: {e}"));

    // 1. The page loads and hears the robot.
    c.goto(&format!("http://{addr}/")).await.unwrap();
    assert_eq!(c.title().await.unwrap(), "Labyrint ground station");
    wait_for(
        &c,
        "return window.labyrint.st.status !== null",
        20,
        "telemetry",
    )
    .await;
    // The goal told is drawn and named before the robot reaches it.
    wait_for(
        &c,
        &format!(
            "return JSON.stringify(window.labyrint.st.toldGoal) === '{}' \
             && document.getElementById('goal').textContent === 'told (1 cell), not reached'",
            serde_json::to_string(&told_goal).unwrap()
        ),
        10,
        "the told goal shown",
    )
    .await;
    let known_before = js(&c, "return window.labyrint.knownCells()")
        .await
        .as_u64()
        .unwrap();

    // 1b. The robot says where its settings came from; "Save to robot" keeps them on it.
    wait_for(
        &c,
        "return document.getElementById('settings').textContent === 'defaults (nothing saved)'",
        10,
        "the settings' source shown",
    )
    .await;
    click(&c, "save").await;
    wait_for(
        &c,
        "return document.getElementById('settings').textContent === 'saved on the robot'",
        10,
        "Save to robot heard by the robot",
    )
    .await;

    // 2. A mission started from the page updates the map.
    click(&c, "start").await;
    wait_for(
        &c,
        &format!(
            "return window.labyrint.knownCells() >= {}",
            known_before + 20
        ),
        60,
        "the map grows as the robot explores",
    )
    .await;
    wait_for(
        &c,
        "return window.labyrint.st.route.length > 1",
        30,
        "a planned route",
    )
    .await;
    wait_for(
        &c,
        "const p = window.labyrint.st.phases; return !!p && p.explore_ms > 0 \
         && document.getElementById('phases').textContent.startsWith('explore')",
        10,
        "the phase times",
    )
    .await;

    // 3. A gain slider changes the gain the robot reports.
    slide(&c, &[("kp", 512)]).await;
    wait_for(
        &c,
        "return window.labyrint.st.gains && window.labyrint.st.gains.k_p === 512 \
         && document.getElementById('kp-reported').textContent === '512'",
        10,
        "the robot reports the new K_P",
    )
    .await;
    // And the run speed slider the run speed (from the cruise speed to 540 mm/s).
    slide(&c, &[("run-speed", 450)]).await;
    wait_for(
        &c,
        "return window.labyrint.st.gains && window.labyrint.st.gains.run_speed_mm_s === 450 \
         && document.getElementById('run-speed-reported').textContent === '450'",
        10,
        "the robot reports the new run speed",
    )
    .await;
    // And the profile's sliders the acceleration, the braking and the turn duty.
    slide(&c, &[("accel", 900), ("brake", 1200), ("turn-duty", 100)]).await;
    wait_for(
        &c,
        "const g = window.labyrint.st.gains; return !!g && g.accel_mm_s2 === 900 \
         && g.brake_mm_s2 === 1200 && g.turn_duty === 100 \
         && document.getElementById('turn-duty-reported').textContent === '100'",
        10,
        "the robot reports the new profile",
    )
    .await;

    // The proof, live, once the goal is found: the toggle beside the flood numbers.
    click(&c, "proof").await;
    wait_for(
        &c,
        "return !!window.labyrint.st.proof \
         && document.getElementById('proofinfo').textContent.startsWith('proof: ')",
        90,
        "the proof drawn once the goal is known",
    )
    .await;

    // A picture of the station during the mission.
    tokio::time::sleep(Duration::from_secs(4)).await;
    let png = c.screenshot().await.unwrap();
    let shot = target_dir().join("station-screenshot.png");
    std::fs::write(&shot, &png).unwrap();
    assert!(png.len() > 10_000, "a real picture: {} bytes", png.len());

    // 4. "Stop" ends the autonomous mission: Manual mode, motors off.
    click(&c, "halt").await;
    wait_for(
        &c,
        "const s = window.labyrint.st; return s.status.mode === 1 \
         && s.control.duty_left === 0 && s.control.duty_right === 0",
        10,
        "the mission stopped",
    )
    .await;
    // 5. Holding the left arrow key spins the robot, releasing it stops it.
    let enc = |v: Value| v["enc_right"].as_i64().unwrap();
    let before = enc(js(&c, "return window.labyrint.st.sensors").await);
    let keys = KeyActions::new("keyboard".into())
        .then(KeyAction::Down {
            value: Key::Left.into(),
        })
        .then(KeyAction::Pause {
            duration: Duration::from_millis(1500),
        });
    c.perform_actions(keys).await.unwrap();
    let during = js(&c, "return window.labyrint.st.control").await;
    assert!(
        during["duty_right"].as_i64().unwrap() > 0 && during["duty_left"].as_i64().unwrap() < 0,
        "spinning left while the key is held: {during}"
    );
    let up = KeyActions::new("keyboard".into()).then(KeyAction::Up {
        value: Key::Left.into(),
    });
    c.perform_actions(up).await.unwrap();
    let after = enc(js(&c, "return window.labyrint.st.sensors").await);
    let moved = (after - before).rem_euclid(65536);
    assert!(moved > 50, "the right wheel turned: {before} -> {after}");
    wait_for(
        &c,
        "const k = window.labyrint.st.control; return k.duty_left === 0 && k.duty_right === 0",
        5,
        "motors stop when the key is released",
    )
    .await;
    let errors = js(
        &c,
        "return window.labyrint.st.link ? window.labyrint.st.link.dropped : 0",
    )
    .await;
    assert_eq!(errors, json!(0), "no frame dropped on the way");
    let lost = js(
        &c,
        "return window.labyrint.st.link ? window.labyrint.st.link.lost : -1",
    )
    .await;
    assert_eq!(lost, json!(0), "no frame lost on the way (sequence gaps)");

    // 6. A page on another origin cannot reach the robot: its WebSocket is refused (403).
    let hostile = hostile_page(addr).await;
    c.goto(&format!("http://{hostile}/")).await.unwrap();
    wait_for(
        &c,
        "return window.outcome !== undefined",
        10,
        "the hostile page's WebSocket settles",
    )
    .await;
    assert_eq!(
        js(&c, "return window.outcome").await,
        json!("refused"),
        "a WebSocket from another origin"
    );
    c.close().await.unwrap();
    // The session was recorded.
    let rec = labyrint_station::record::Recording::read(&record).unwrap();
    assert!(rec.entries.len() > 100);
}
