//! Links `labyrint-core` and `labyrint-proto` into an ATmega1284P binary, so that `cargo xtask avr-check` can prove
//! the core builds for the chip and report its code size. It fills a map, reads a route and
//! checks the proof once, takes a few mission steps and control steps, then spins; nothing is optimised away thanks to `black_box`.
#![no_std]
#![no_main]

use core::hint::black_box;
use labyrint_core::{
    Cell, FillMode, Flood, Heading, Inputs, Knowledge, Map, Mission, Observation, Params, Proof,
    Robot, Route, SensorFrame, Stop, StopRule, Strategy,
};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Called by avr-libc's start-up code.
#[no_mangle]
pub extern "C" fn main() -> ! {
    let mut map = Map::new();
    let mut flood = Flood::new();
    let n = black_box(12u16);
    for c in 0..n {
        map.set(Cell::new(3, c), Knowledge::Open);
    }
    let fill = flood.fill(
        &mut map,
        Cell::new(3, 0),
        FillMode::Known,
        black_box(Stop::FirstUnexplored),
    );
    black_box(&fill);
    let route: Result<Option<Route<64>>, _> = Route::plan(
        &mut flood,
        &mut map,
        Cell::new(3, 0),
        Heading::East,
        Cell::new(3, n - 1),
    );
    black_box(&route);
    let proof = Proof::check(&mut flood, &mut map, Cell::new(3, 0), Cell::new(3, n - 1));
    black_box(&proof);
    // The cell-level mission with every strategy, as the firmware will run it.
    let mut mission = Mission::new(black_box(Strategy::Best), StopRule::Proven);
    for _ in 0..black_box(4) {
        let obs = black_box(Observation {
            left_blocked: true,
            right_blocked: true,
            ahead_open: 2,
            ahead_blocked: false,
            on_goal: false,
            blind: (false, false),
        });
        black_box(mission.step(&obs).ok());
    }
    // The control module's step function, as the firmware will call it every T_s.
    let mut robot = Robot::new(mission, Params::default());
    for i in 0..black_box(8u16) {
        let inputs = black_box(Inputs {
            frame: SensorFrame {
                side_mm: [100, 100, 100, 100],
                front_mm: 800,
                gyro_mrad_s: 0,
                enc_left: i * 10,
                enc_right: i * 10,
                on_goal: false,
            },
            start: true,
            loaded: false,
        });
        black_box(robot.step(&inputs));
    }
    // The link protocol: a telemetry frame out, a command frame in.
    let mut out = [0u8; labyrint_proto::MAX_FRAME];
    let n = labyrint_proto::encode(
        &labyrint_proto::ToPc::Heartbeat {
            t_ms: black_box(20),
        },
        black_box(1),
        &mut out,
    );
    let mut decoder = labyrint_proto::Decoder::<labyrint_proto::ToRobot>::new();
    for &b in &out[..n] {
        black_box(decoder.push(black_box(b)));
    }
    loop {
        black_box(&map);
    }
}
