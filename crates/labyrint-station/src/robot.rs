//! A simulated robot that speaks the link protocol: the core's control module in the physics
//! simulator's world, with the firmware's side of the link (decode commands, act on them, send
//! telemetry). The station talks to it exactly as to a real robot: bytes both ways.

use labyrint_core::control::hal::{ChipStats, PcLink};
use labyrint_core::control::robot::Robot;
use labyrint_core::control::settings::Source;
use labyrint_core::link::remote::RemoteLink;
use labyrint_core::Mission;
use labyrint_maze::Maze;
use labyrint_sim::physics::{Config, Report, World};

/// Map rows sent per tick: the whole map every eight ticks (160 ms).
const ROWS_PER_TICK: u8 = 4;

/// The robot's side of the link, in the simulator.
pub struct SimRobot<'a> {
    world: World<'a>,
    robot: Robot,
    link: RemoteLink,
}

impl<'a> SimRobot<'a> {
    /// A robot at rest on the maze's start, waiting for the start command.
    pub fn new(maze: &'a Maze, cfg: &Config) -> SimRobot<'a> {
        let cfg = Config {
            time_limit_s: f64::INFINITY,
            ..*cfg
        };
        // Its defaults are the description's; nothing saved yet.
        let mut link = RemoteLink::new(ROWS_PER_TICK);
        link.boot(cfg.params, Source::Blank);
        SimRobot {
            world: World::new(maze, &cfg),
            robot: Robot::new(
                cfg.brief.brief(maze, Mission::new(cfg.strategy, cfg.stop)),
                cfg.params,
            ),
            link,
        }
    }

    /// The control module (for tests).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// One control period: the bytes that came over the link in, the telemetry frames out.
    /// The start and package-loaded buttons are the station's commands (the world's hand
    /// still loads the package after its loading time).
    pub fn tick(&mut self, rx: &[u8], tx: &mut Vec<u8>) {
        for &b in rx {
            self.link.receive(b, &mut self.robot);
        }
        // The simulated robot has no EEPROM and no power cycle: "Save to robot" and
        // "Restore defaults" change what it says of its settings (and the defaults come
        // back), nothing is kept beyond the session.
        let _ = self.link.settings_request();
        let mut inputs = self.world.inputs();
        let (start, loaded) = self.link.buttons();
        inputs.start = start;
        inputs.loaded |= loaded;
        let out = self.robot.step(&inputs);
        self.world.report(Report {
            state: self.robot.state(),
            phase: self.robot.mission().phase(),
            junction: out.telemetry.junction,
        });
        self.world.advance((out.left, out.right));
        self.link
            .telemetry(&self.robot, &inputs, &out, ChipStats::default(), |b| {
                tx.extend_from_slice(b)
            });
    }
}
