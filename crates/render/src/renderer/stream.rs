//! Changes between frames, for scenes that arrive frame by frame (a streamed RIB animation):
//! the camera, the lights, an object's pose, objects added (each with a new shadermap) and
//! objects hidden (gone from the frame, their shadermaps and statistics kept).
//!
//! The paper keeps a shadermap while its object's static inputs stay the same; a caller that
//! reads frames one at a time decides which objects are the same (`scenes::rib`'s identity
//! rule) and tells the renderer with these calls. Invariant: an object is never removed, so
//! object indices, map ids and report rows stay valid for the whole run.

use super::{register, BindingDecision, Renderer};
use crate::animation::Animated;
use crate::camera::Camera;
use crate::error::RenderError;
use crate::light::Light;
use crate::scene::Object;
use crate::transform::Transform;

impl Renderer {
    /// Frames from now on are seen through `camera` (resized to the settings' image size).
    pub fn set_camera(&mut self, camera: Camera) -> Result<(), RenderError> {
        self.camera = camera.resized(self.settings.width, self.settings.height)?;
        self.scene.camera = camera;
        Ok(())
    }

    /// Frames from now on are lit by `lights`.
    pub fn set_lights(&mut self, lights: Vec<Light>) {
        self.scene.lights = lights;
    }

    /// Object `object` moves rigidly: its shadermap is kept (paper §3: the static phase is in
    /// object space). Out-of-range indices are ignored.
    pub fn set_pose(&mut self, object: usize, world_from_object: Animated<Transform>) {
        if let Some(o) = self.scene.objects.get_mut(object) {
            o.world_from_object = world_from_object;
        }
    }

    /// Whether object `object` is drawn (a hidden object keeps its shadermap and report row).
    pub fn set_visible(&mut self, object: usize, visible: bool) {
        if let Some(h) = self.hidden.get_mut(object) {
            *h = !visible;
        }
    }

    /// Adds an object with a new shadermap; returns its index.
    pub fn add_object(&mut self, object: Object) -> Result<usize, RenderError> {
        let (map, clock) = register(&mut self.cache, &self.settings, &object)?;
        let mesh = match &object.mesh {
            Some(mesh) => mesh.as_ref().clone(),
            None => object.surface.tessellate(object.tessellation),
        };
        self.maps.push(map);
        self.clocks.push(clock);
        self.meshes.push(mesh);
        self.hidden.push(false);
        self.tallies.push(Default::default());
        self.decisions.push(BindingDecision::initial(
            super::policy(&self.settings, &object),
            self.settings.mode,
        ));
        self.judged_since.push(None);
        self.scene.objects.push(object);
        Ok(self.scene.objects.len() - 1)
    }
}
