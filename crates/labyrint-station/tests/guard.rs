//! The station's guard on a real server, by raw HTTP: a WebSocket upgrade from a foreign
//! `Origin` gets 403, so does any request with a foreign `Host` (DNS rebinding); served
//! beyond the loopback, a request without the token gets 403, the token in the URL sets the
//! cookie and the cookie lets the page and its WebSocket in.

use labyrint_sim::physics::Config;
use labyrint_station::guard::Guard;
use labyrint_station::hub::{Hub, StationMsg};
use labyrint_station::{link, server};
use std::net::SocketAddr;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

async fn station(bind: &str, token: Option<&str>) -> SocketAddr {
    let maze = labyrint_maze::parse(
        "default.maze",
        include_str!("../../labyrint/mazes/default.maze"),
    )
    .expect("built-in maze");
    let link = link::simulated(maze, Config::default(), 1.0);
    let listener = tokio::net::TcpListener::bind(bind).await.unwrap();
    let addr = listener.local_addr().unwrap();
    let guard = Guard::new(addr, token.map(String::from)).unwrap();
    let source = StationMsg::Source {
        name: "guard test".into(),
        replay: false,
        told_goal: Vec::new(),
    };
    tokio::spawn(server::serve(listener, link, Hub::new(None), source, guard));
    addr
}

/// Sends `GET path` with these extra header lines to `addr`; returns the response head.
async fn get(addr: SocketAddr, path: &str, headers: &[String]) -> String {
    let mut s = tokio::net::TcpStream::connect(("127.0.0.1", addr.port()))
        .await
        .unwrap();
    let mut req = format!("GET {path} HTTP/1.1\r\n");
    for h in headers {
        req.push_str(h);
        req.push_str("\r\n");
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).await.unwrap();
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    // The head is all we need: read until its end.
    while !got.windows(4).any(|w| w == b"\r\n\r\n") {
        let n = tokio::time::timeout(std::time::Duration::from_secs(10), s.read(&mut buf))
            .await
            .expect("an answer within 10 s")
            .unwrap();
        if n == 0 {
            break;
        }
        got.extend_from_slice(&buf[..n]);
    }
    String::from_utf8_lossy(&got).into_owned()
}

fn upgrade(host: &str, origin: Option<&str>) -> Vec<String> {
    let mut h = vec![
        format!("Host: {host}"),
        "Upgrade: websocket".into(),
        "Connection: Upgrade".into(),
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==".into(),
        "Sec-WebSocket-Version: 13".into(),
    ];
    if let Some(o) = origin {
        h.push(format!("Origin: {o}"));
    }
    h
}

fn status(head: &str) -> &str {
    head.split(' ').nth(1).unwrap_or("")
}

#[tokio::test]
async fn foreign_origin_and_host_are_refused() {
    let addr = station("127.0.0.1:0", None).await;
    let own = format!("127.0.0.1:{}", addr.port());
    let page = get(addr, "/", &[format!("Host: {own}")]).await;
    assert_eq!(status(&page), "200", "{page}");
    let local = get(addr, "/", &[format!("Host: localhost:{}", addr.port())]).await;
    assert_eq!(status(&local), "200", "{local}");
    // DNS rebinding: the hostile name reaches 127.0.0.1 but says its own name.
    let rebound = get(addr, "/", &[format!("Host: evil.example:{}", addr.port())]).await;
    assert_eq!(status(&rebound), "403", "{rebound}");
    let ws = get(addr, "/ws", &upgrade(&own, Some(&format!("http://{own}")))).await;
    assert_eq!(status(&ws), "101", "{ws}");
    let foreign = get(addr, "/ws", &upgrade(&own, Some("http://evil.example"))).await;
    assert_eq!(status(&foreign), "403", "{foreign}");
    let other_port = get(addr, "/ws", &upgrade(&own, Some("http://127.0.0.1:1"))).await;
    assert_eq!(status(&other_port), "403", "{other_port}");
    let rebound_ws = get(
        addr,
        "/ws",
        &upgrade(
            &format!("evil.example:{}", addr.port()),
            Some(&format!("http://evil.example:{}", addr.port())),
        ),
    )
    .await;
    assert_eq!(status(&rebound_ws), "403", "{rebound_ws}");
}

#[tokio::test]
async fn beyond_the_loopback_the_token_is_required() {
    let token = Guard::random_token().unwrap();
    assert_eq!(token.len(), 32);
    let addr = station("0.0.0.0:0", Some(&token)).await;
    let host = format!("robot.local:{}", addr.port());
    let bare = get(addr, "/", &[format!("Host: {host}")]).await;
    assert_eq!(status(&bare), "403", "{bare}");
    let wrong = get(addr, "/?token=0123", &[format!("Host: {host}")]).await;
    assert_eq!(status(&wrong), "403", "{wrong}");
    let ws_bare = get(
        addr,
        "/ws",
        &upgrade(&host, Some(&format!("http://{host}"))),
    )
    .await;
    assert_eq!(status(&ws_bare), "403", "{ws_bare}");
    let first = get(
        addr,
        &format!("/?token={token}"),
        &[format!("Host: {host}")],
    )
    .await;
    assert_eq!(status(&first), "200", "{first}");
    let cookie = first
        .lines()
        .find_map(|l| l.strip_prefix("set-cookie: "))
        .unwrap_or_else(|| panic!("the token sets a cookie: {first}"));
    assert!(
        cookie.starts_with(&format!("labyrint_token={token};")),
        "{cookie}"
    );
    assert!(cookie.contains("HttpOnly") && cookie.contains("SameSite=Strict"));
    let again = get(
        addr,
        "/",
        &[
            format!("Host: {host}"),
            format!("Cookie: labyrint_token={token}"),
        ],
    )
    .await;
    assert_eq!(status(&again), "200", "{again}");
    let mut ws = upgrade(&host, Some(&format!("http://{host}")));
    ws.push(format!("Cookie: labyrint_token={token}"));
    let ws = get(addr, "/ws", &ws).await;
    assert_eq!(status(&ws), "101", "{ws}");
}
