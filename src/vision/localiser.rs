//! One camera frame in, one Fig. 3.8 packet out (thesis 3.3): detect the markers, keep the
//! robots' ids, place each on the map, and count what was refused and why.

use super::camera::CameraModel;
use super::detector::MarkerDetector;
use super::floor::FloorRegistration;
use super::marker::{locate, LocatedMarker, MarkerCorners, MarkerGeometry, Refused};
use crate::proto::wire;
use opencv::core::Mat;

/// What one frame gave.
#[derive(Clone, Debug, Default)]
pub struct FrameReport {
    /// The robots' markers, placed, in id order.
    pub located: Vec<LocatedMarker>,
    /// Every detection, before filtering (for the debug view).
    pub detected: Vec<MarkerCorners>,
    /// Robots' markers found but refused, with the reason.
    pub refused: Vec<(u32, Refused)>,
    /// Markers found whose id is not a robot's (another tag in view, or a misread).
    pub foreign: Vec<u32>,
}

impl FrameReport {
    /// The Fig. 3.8 packet for this frame.
    pub fn packet(&self) -> Vec<u8> {
        wire::encode_camera_frame(self.located.iter().map(|m| (m.id, m.pose, m.depth_m)))
    }
}

pub struct Localiser {
    pub camera: CameraModel,
    pub floor: FloorRegistration,
    pub geometry: MarkerGeometry,
    /// The robots' marker ids (`--markers`); others are reported as foreign and not sent.
    pub robots: Vec<u32>,
    pub detector: MarkerDetector,
}

impl Localiser {
    pub fn frame(&mut self, frame: &Mat) -> opencv::Result<FrameReport> {
        let detected = self.detector.detect_wanted(frame, &self.robots)?;
        let mut report = FrameReport::default();
        for marker in &detected {
            if !self.robots.contains(&marker.id) {
                report.foreign.push(marker.id);
                continue;
            }
            // The same id twice in one frame: a misread or a copy of a robot's marker. Both are
            // refused rather than guessing which is the robot.
            if detected.iter().filter(|m| m.id == marker.id).count() > 1 {
                if !report.refused.iter().any(|(id, _)| *id == marker.id) {
                    report.refused.push((marker.id, Refused::Duplicate));
                }
                continue;
            }
            match locate(&self.camera, &self.floor, &self.geometry, marker) {
                Ok(located) => report.located.push(located),
                Err(why) => report.refused.push((marker.id, why)),
            }
        }
        report.located.sort_by_key(|m| m.id);
        report.detected = detected;
        Ok(report)
    }
}
