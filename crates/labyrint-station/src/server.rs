//! The web server: the page, and a WebSocket per page carrying telemetry (JSON, one message
//! per WebSocket message) to it and commands (JSON [`ToRobot`]) from it.

use crate::guard::{self, Guard};
use crate::hub::{Hub, PageMsg, StationMsg};
use crate::link::Link;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::response::{Html, IntoResponse};
use axum::routing::get;
use axum::Router;
use labyrint_proto::ToRobot;
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use tokio::net::TcpListener;
use tokio::sync::broadcast;

/// The page: one file, plain JavaScript and canvas.
pub const INDEX_HTML: &str = include_str!("../page/index.html");

struct App {
    hub: Arc<Mutex<Hub>>,
    commands: Mutex<Sender<ToRobot>>,
    pages: broadcast::Sender<String>,
    source: StationMsg,
}

fn json(m: &PageMsg) -> String {
    serde_json::to_string(m).unwrap_or_else(|e| format!("{{\"Error\":\"{e}\"}}"))
}

/// Serves the station on `listener` until the process ends: telemetry from `link` goes
/// through `hub` (model, recording) to every page; commands from pages go to the robot.
/// Every request passes `guard` first ([`guard`]: the station's own `Host`, its own
/// `Origin` on the WebSocket, the token beyond the loopback).
///
/// # Errors
///
/// If the server fails.
pub async fn serve(
    listener: TcpListener,
    link: Link,
    hub: Hub,
    source: StationMsg,
    guard: Guard,
) -> std::io::Result<()> {
    let (pages, _) = broadcast::channel::<String>(8192);
    let hub = Arc::new(Mutex::new(hub));
    let Link {
        telemetry,
        commands,
        stats,
    } = link;
    // The bridge: a plain thread, since the link's receiver blocks.
    {
        let (hub, pages) = (hub.clone(), pages.clone());
        std::thread::spawn(move || {
            let mut n = 0u32;
            for msg in telemetry.iter() {
                let out = match hub.lock() {
                    Ok(mut h) => h.telemetry(msg),
                    Err(_) => return,
                };
                for m in &out {
                    let _ = pages.send(json(m));
                }
                n = n.wrapping_add(1);
                if n % 50 == 0 {
                    if let Ok(s) = stats.lock() {
                        let _ = pages.send(json(&Hub::link(&s)));
                    }
                }
            }
        });
    }
    let app = Arc::new(App {
        hub,
        commands: Mutex::new(commands),
        pages,
        source,
    });
    let router = Router::new()
        .route("/", get(|| async { Html(INDEX_HTML) }))
        .route("/ws", get(ws))
        .with_state(app)
        .layer(axum::middleware::from_fn_with_state(
            Arc::new(guard),
            guard::layer,
        ));
    axum::serve(listener, router).await
}

async fn ws(upgrade: WebSocketUpgrade, State(app): State<Arc<App>>) -> impl IntoResponse {
    upgrade.on_upgrade(move |socket| page(socket, app))
}

async fn page(mut socket: WebSocket, app: Arc<App>) {
    let mut rx = app.pages.subscribe();
    let snapshot = match app.hub.lock() {
        Ok(h) => h.model.snapshot(),
        Err(_) => return,
    };
    let first = std::iter::once(PageMsg::Station(app.source.clone())).chain(snapshot);
    for m in first {
        if socket.send(Message::Text(json(&m).into())).await.is_err() {
            return;
        }
    }
    loop {
        tokio::select! {
            out = rx.recv() => match out {
                Ok(text) => {
                    if socket.send(Message::Text(text.into())).await.is_err() {
                        return;
                    }
                }
                Err(broadcast::error::RecvError::Lagged(_)) => {}
                Err(broadcast::error::RecvError::Closed) => return,
            },
            got = socket.recv() => match got {
                Some(Ok(Message::Text(t))) => match serde_json::from_str::<ToRobot>(&t) {
                    Ok(cmd) => {
                        if let Ok(mut h) = app.hub.lock() {
                            h.command(cmd);
                        }
                        if let Ok(c) = app.commands.lock() {
                            let _ = c.send(cmd);
                        }
                    }
                    Err(e) => {
                        let err = serde_json::json!({ "Error": format!("bad command {t:?}: {e}") });
                        if socket.send(Message::Text(err.to_string().into())).await.is_err() {
                            return;
                        }
                    }
                },
                Some(Ok(Message::Close(_))) | None | Some(Err(_)) => return,
                Some(Ok(_)) => {}
            },
        }
    }
}
