//! The station's model of the robot, fed by telemetry, and what it tells the pages.

use crate::record::{Entry, Recorder};
use labyrint_core::{Cell, FillMode, Flood, Knowledge, Map, Stop};
use labyrint_proto::{Stats, ToPc, ToRobot, NO_CELL};
use serde::Serialize;

/// What the station adds to the robot's own messages, for the pages.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub enum StationMsg {
    /// The planned route: the robot's cell first, then each cell to its target (the
    /// planner's target while exploring, the start or the goal on the fixed legs).
    Route {
        /// Map cell indices.
        cells: Vec<u16>,
    },
    /// The station's side of the link.
    Link {
        /// Frames decoded.
        ok: u32,
        /// Malformed frames dropped.
        dropped: u32,
        /// Frames lost, by sequence numbers.
        lost: u32,
    },
    /// The proof as it stands (SPEC 4.5), once the goal is known: the shortest start-goal
    /// route through known-open cells, the shortest with unexplored cells taken as open, and
    /// each unexplored cell on some optimistic path with its optimistic detour (the length
    /// of the shortest start-goal path through it). Proven when the two routes are equally
    /// long: no detour is then shorter than the known route.
    Proof {
        /// Map cells of the known route, start first (empty: none yet).
        known: Vec<u16>,
        /// Map cells of the optimistic route, start first.
        optimistic: Vec<u16>,
        /// (map cell, detour) of each unexplored cell an optimistic path reaches.
        detours: Vec<(u16, u16)>,
    },
    /// What this station shows.
    Source {
        /// Where the telemetry comes from.
        name: String,
        /// A replay: commands are not sent anywhere.
        replay: bool,
        /// The map cells of the goal the robot was told before the start (`--goal known`,
        /// `--rules micromouse`), drawn from the start; empty when it is to be seen.
        told_goal: Vec<u16>,
    },
}

/// One message for the pages: the robot's, or the station's.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum PageMsg {
    /// From the robot.
    Robot(ToPc),
    /// From the station.
    Station(StationMsg),
}

/// The last of everything the robot said, and the map it is building.
#[derive(Clone)]
pub struct Model {
    /// The robot's map bytes, as received row by row.
    pub map: Map,
    /// The last status.
    pub status: Option<ToPc>,
    /// The last gains.
    pub gains: Option<ToPc>,
    /// The last sensor frame.
    pub sensors: Option<ToPc>,
    /// The last controller terms.
    pub control: Option<ToPc>,
    /// The last phase times.
    pub phases: Option<ToPc>,
    /// The last route.
    pub route: Vec<u16>,
}

impl Default for Model {
    fn default() -> Self {
        Model {
            map: Map::new(),
            status: None,
            gains: None,
            sensors: None,
            control: None,
            phases: None,
            route: Vec::new(),
        }
    }
}

impl Model {
    /// Takes in one telemetry message. Returns whether the map changed (the robot sends its
    /// rows round-robin, most of them as they were).
    pub fn apply(&mut self, msg: &ToPc) -> bool {
        match *msg {
            ToPc::MapRow { row, bytes } => {
                let r = (row as usize % 32) * 32;
                if self.map.bytes()[r..r + 32] == bytes {
                    return false;
                }
                let mut all = *self.map.bytes();
                all[r..r + 32].copy_from_slice(&bytes);
                self.map = Map::from_bytes(all);
                return true;
            }
            ToPc::Status { .. } => self.status = Some(*msg),
            ToPc::Gains { .. } => self.gains = Some(*msg),
            ToPc::Sensors { .. } => self.sensors = Some(*msg),
            ToPc::Control { .. } => self.control = Some(*msg),
            ToPc::PhaseTimes { .. } => self.phases = Some(*msg),
            ToPc::Heartbeat { .. }
            | ToPc::LinkStats { .. }
            | ToPc::Chip { .. }
            | ToPc::Settings { .. } => {}
        }
        false
    }

    /// Where the robot is heading: the planner's target, else the start or the goal by task.
    fn destination(&self) -> Option<(Cell, Cell)> {
        let Some(ToPc::Status {
            cell,
            task,
            goal,
            target,
            ..
        }) = self.status
        else {
            return None;
        };
        let here = Cell::from_index(cell);
        let dest = match task {
            0 if target != NO_CELL => target,
            1 | 2 | 4 => Cell::ORIGIN.index() as u16,
            3 if goal != NO_CELL => goal,
            _ => return None,
        };
        Some((here, Cell::from_index(dest)))
    }

    /// The proof as it stands, once the robot knows its goal (see [`StationMsg::Proof`]).
    pub fn proof(&self) -> Option<StationMsg> {
        let Some(ToPc::Status { goal, .. }) = self.status else {
            return None;
        };
        if goal == NO_CELL {
            return None;
        }
        let (start, goal) = (Cell::ORIGIN, Cell::from_index(goal));
        let known = |c: Cell| self.map.knowledge(c) == Knowledge::Open;
        let optimistic = |c: Cell| self.map.knowledge(c) != Knowledge::Blocked;
        let from_start = Self::torus_distances(start, &optimistic);
        let from_goal = Self::torus_distances(goal, &optimistic);
        let detours = (0..1024u16)
            .filter(|&i| self.map.knowledge(Cell::from_index(i)) == Knowledge::Unexplored)
            .filter_map(|i| Some((i, from_start[i as usize]? + from_goal[i as usize]?)))
            .collect();
        Some(StationMsg::Proof {
            known: Self::torus_path(start, goal, &known),
            optimistic: Self::torus_path(start, goal, &optimistic),
            detours,
        })
    }

    /// The shortest route through known cells from the robot to its destination.
    pub fn plan(&self) -> Vec<u16> {
        let Some((here, dest)) = self.destination() else {
            return Vec::new();
        };
        let mut map = self.map.clone();
        let mut flood = Flood::new();
        let Ok(fill) = flood.fill(&mut map, dest, FillMode::Known, Stop::Target(here)) else {
            return Vec::new();
        };
        let Some((_, dist)) = fill.found else {
            return Vec::new();
        };
        let mut cells = vec![here.index() as u16];
        let _ = labyrint_core::mapping::route::walk(
            &map,
            here,
            labyrint_core::Heading::North,
            dist,
            |c, _| {
                cells.push(c.index() as u16);
                false
            },
        );
        cells
    }

    /// Breadth-first distances on the map's torus from `from` through the cells `pass` lets
    /// through.
    fn torus_distances(from: Cell, pass: &dyn Fn(Cell) -> bool) -> Vec<Option<u16>> {
        let mut d = vec![None; 1024];
        if !pass(from) {
            return d;
        }
        d[from.index()] = Some(0);
        let mut q = std::collections::VecDeque::from([from]);
        while let Some(c) = q.pop_front() {
            let here = d[c.index()].unwrap_or(0);
            for h in labyrint_core::Heading::ALL {
                let n = c.step(h);
                if d[n.index()].is_none() && pass(n) {
                    d[n.index()] = Some(here + 1);
                    q.push_back(n);
                }
            }
        }
        d
    }

    /// A shortest path on the torus from `a` to `b` through the cells `pass` lets through, as map
    /// cell indices (empty if none).
    fn torus_path(a: Cell, b: Cell, pass: &dyn Fn(Cell) -> bool) -> Vec<u16> {
        let to_b = Self::torus_distances(b, pass);
        let Some(mut left) = to_b[a.index()] else {
            return Vec::new();
        };
        let mut out = vec![a.index() as u16];
        let mut c = a;
        while left > 0 {
            let Some(n) = labyrint_core::Heading::ALL
                .into_iter()
                .map(|h| c.step(h))
                .find(|n| to_b[n.index()] == Some(left - 1))
            else {
                break;
            };
            out.push(n.index() as u16);
            c = n;
            left -= 1;
        }
        out
    }

    /// Everything a page that just connected needs, as messages.
    pub fn snapshot(&self) -> Vec<PageMsg> {
        let mut out = Vec::new();
        let bytes = self.map.bytes();
        for row in 0..32 {
            let mut r = [0u8; 32];
            r.copy_from_slice(&bytes[row * 32..row * 32 + 32]);
            out.push(PageMsg::Robot(ToPc::MapRow {
                row: row as u8,
                bytes: r,
            }));
        }
        for m in [
            self.status,
            self.gains,
            self.sensors,
            self.control,
            self.phases,
        ]
        .into_iter()
        .flatten()
        {
            out.push(PageMsg::Robot(m));
        }
        out.push(PageMsg::Station(StationMsg::Route {
            cells: self.route.clone(),
        }));
        out.extend(self.proof().map(PageMsg::Station));
        out
    }
}

/// The station's core: the model, the recording, and the messages for the pages.
pub struct Hub {
    /// The model.
    pub model: Model,
    recorder: Option<Recorder>,
    /// The first error writing the recording, if any.
    pub record_error: Option<String>,
    last_plan_key: Option<(u16, u16, u16)>,
    map_changed: bool,
}

impl Hub {
    /// A hub recording to `recorder`, if given.
    pub fn new(recorder: Option<Recorder>) -> Hub {
        Hub {
            model: Model::default(),
            recorder,
            record_error: None,
            last_plan_key: None,
            map_changed: false,
        }
    }

    fn record(&mut self, entry: Entry) {
        if let Some(r) = &mut self.recorder {
            if let Err(e) = r.write(&entry) {
                self.record_error.get_or_insert(e);
            }
        }
    }

    fn now(&self) -> u64 {
        self.recorder.as_ref().map_or(0, |r| r.now_ms())
    }

    /// A telemetry message: recorded, applied, and turned into messages for the pages.
    pub fn telemetry(&mut self, msg: ToPc) -> Vec<PageMsg> {
        self.record(Entry::Robot {
            t_ms: self.now(),
            msg,
        });
        self.replayed(msg)
    }

    /// Like [`Hub::telemetry`] but not recorded (a replay).
    pub fn replayed(&mut self, msg: ToPc) -> Vec<PageMsg> {
        // A new route only when the pose, the target, the task or the map changed.
        self.map_changed |= self.model.apply(&msg);
        let mut out = vec![PageMsg::Robot(msg)];
        if let ToPc::Status {
            cell, target, task, ..
        } = msg
        {
            let key = (cell, target, task as u16);
            if self.last_plan_key != Some(key) || self.map_changed {
                self.last_plan_key = Some(key);
                self.map_changed = false;
                self.model.route = self.model.plan();
                out.push(PageMsg::Station(StationMsg::Route {
                    cells: self.model.route.clone(),
                }));
                if let Some(p) = self.model.proof() {
                    out.push(PageMsg::Station(p));
                }
            }
        }
        out
    }

    /// A command from a page: recorded.
    pub fn command(&mut self, msg: ToRobot) {
        self.record(Entry::Station {
            t_ms: self.now(),
            msg,
        });
    }

    /// The link's counts, for the pages.
    pub fn link(stats: &Stats) -> PageMsg {
        PageMsg::Station(StationMsg::Link {
            ok: stats.ok,
            dropped: stats.dropped(),
            lost: stats.seq_gaps,
        })
    }
}
