//! Camera views: the survey's photos (100 headings at every survey point), rendered in
//! batches, and single views.

use crate::camera::{Camera, CameraError, Conditions, View};
use crate::scene::SurveyPoint;

/// Headings the survey photographs at every point.
pub const HEADINGS_PER_POINT: usize = 100;

/// Angle between two consecutive headings, in degrees.
const HEADING_STEP_DEG: f32 = 3.6;

/// `count` views of the survey's photos: [`HEADINGS_PER_POINT`] headings at every one of
/// `points`, in survey order, cycled.
pub fn survey_views(points: &[SurveyPoint], count: usize) -> Vec<View> {
    let step_rad = HEADING_STEP_DEG.to_radians();
    (0..count)
        .map(|i| {
            let p = &points[(i / HEADINGS_PER_POINT) % points.len()];
            View {
                x: p.at[0],
                y: p.at[1],
                yaw_rad: (i % HEADINGS_PER_POINT) as f32 * step_rad,
            }
        })
        .collect()
}

/// Renders `views` in batches of the camera's capacity (one submit and readback each) and
/// returns the triangles drawn.
pub fn render_batched(
    camera: &mut Camera,
    views: &[View],
    conditions: &Conditions,
) -> Result<u64, CameraError> {
    let cap = camera.batch_capacity().max(1) as usize;
    let mut triangles = 0;
    for chunk in views.chunks(cap) {
        camera.render(chunk, conditions)?;
        triangles += camera.last_triangles();
    }
    Ok(triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn survey_views_turn_100_times_at_each_point_then_move_on_and_cycle() {
        let points: Vec<SurveyPoint> = [[1.0, 2.0], [3.0, 4.0]]
            .iter()
            .enumerate()
            .map(|(index, &at)| SurveyPoint {
                index,
                at,
                room: None,
            })
            .collect();
        let views = survey_views(&points, 201);
        assert_eq!(views.len(), 201);
        assert_eq!((views[0].x, views[0].y, views[0].yaw_rad), (1.0, 2.0, 0.0));
        assert!((views[99].yaw_rad - 99.0 * 3.6f32.to_radians()).abs() < 1e-6);
        assert_eq!(
            (views[100].x, views[100].y, views[100].yaw_rad),
            (3.0, 4.0, 0.0)
        );
        assert_eq!((views[200].x, views[200].y), (1.0, 2.0));
    }
}
