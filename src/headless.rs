//! Headless rendering of a stage: what `kinema render`, its benchmark, the export and the GPU
//! tests use. A frame goes through `stage::draw_data`, exactly as in the window; a label, if
//! any, is painted over it before it is read back.

use std::time::{Duration, Instant};

use glam::{Vec2, Vec3};

use crate::camera::OrbitCamera;
use crate::posing::{self, Posing};
use crate::render::offscreen::{
    FrameTiming, Image, OFFSCREEN_FORMAT, Offscreen, OffscreenError, PendingRead, Readback,
    TEXT_VIEW_FORMAT,
};
use crate::render::text::{Label, TextPainter};
use crate::render::{AdapterPreference, DrawData, Gpu, GpuError, SceneRenderer};
use crate::stage::{
    Figures, FrameSettings, FrameTarget, GpuFrame, GpuStage, PosedFigures, Stage, StageOptions,
    Strobe, draw_data,
};

pub struct Headless {
    pub gpu: Gpu,
    preference: AdapterPreference,
    requested_samples: u32,
    renderer: SceneRenderer,
    offscreen: Offscreen,
    pub stage: Stage,
    /// What the last frame showed of the stage (`Stage::build`'s output, or the overlays
    /// and copy 0's points beside GPU FK's figures).
    pub figures: Figures,
    pub options: StageOptions,
    pub camera: OrbitCamera,
    pub show_grid: bool,
    /// Text painted over every image rendered (`kinema render --label`).
    pub label: Option<Label>,
    /// Made on the first labelled image.
    text: Option<TextPainter>,
    /// Pose and build instances on the GPU (`--fk gpu`) instead of `Stage::build`, where
    /// `posing` allows it.
    pub fk_on_gpu: bool,
    /// The GPU's figures, made on the first frame drawn with `fk_on_gpu`.
    gpu_stage: Option<GpuStage>,
    /// Why GPU FK cannot pose here (it failed to start or to run): the CPU poses instead.
    gpu_fk_failure: Option<String>,
}

/// What one frame shows: the stage at one moment, or every moment of a strobe.
#[derive(Clone, Copy)]
enum Moments<'a> {
    At(f64),
    Strobe(&'a Strobe),
}

/// Where one frame's time went.
#[derive(Clone, Copy, Debug, Default)]
pub struct HeadlessTiming {
    /// Pose evaluation and instance building.
    pub pose_and_instances: Duration,
    /// Upload and command recording.
    pub encode: Duration,
    /// Submission to completion on the GPU.
    pub gpu: Duration,
}

impl Headless {
    /// `samples`: 1 for predictable images (tests), 4 for MSAA where supported.
    pub fn new(
        preference: AdapterPreference,
        stage: Stage,
        options: StageOptions,
        width: u32,
        height: u32,
        samples: u32,
    ) -> Result<Headless, GpuError> {
        let (gpu, renderer, offscreen) = Self::gpu_resources(preference, samples, width, height)?;
        let mut camera = OrbitCamera::default();
        camera.fit(&stage.bounds(options.copies), offscreen.aspect());
        Ok(Headless {
            gpu,
            preference,
            requested_samples: samples,
            renderer,
            offscreen,
            stage,
            figures: Figures::default(),
            options,
            camera,
            show_grid: true,
            label: None,
            text: None,
            fk_on_gpu: false,
            gpu_stage: None,
            gpu_fk_failure: None,
        })
    }

    fn gpu_resources(
        preference: AdapterPreference,
        samples: u32,
        width: u32,
        height: u32,
    ) -> Result<(Gpu, SceneRenderer, Offscreen), GpuError> {
        let gpu = Gpu::headless(preference)?;
        let samples = if samples > 1 {
            gpu.max_msaa_samples(OFFSCREEN_FORMAT)
        } else {
            1
        };
        let renderer = SceneRenderer::new(&gpu.device, OFFSCREEN_FORMAT, samples);
        let offscreen = Offscreen::new(&gpu, &renderer, width, height);
        Ok((gpu, renderer, offscreen))
    }

    /// Points the camera at what is shown at `times`, keeping its angles (as `kinema render`
    /// does for the frames it writes).
    pub fn fit_moments(&mut self, times: &[f64]) {
        let bounds = self.stage.bounds_at(times, &self.options);
        self.camera.fit(&bounds, self.offscreen.aspect());
    }

    /// Points the camera at every moment of `strobe`, shifted as drawn, keeping its angles.
    pub fn fit_strobe(&mut self, strobe: &Strobe) {
        let bounds = self.stage.strobe_bounds(strobe, &self.options);
        self.camera.fit(&bounds, self.offscreen.aspect());
    }

    /// Where a display-space point lands in the image.
    pub fn project(&self, point: Vec3, size: Vec2) -> Option<Vec2> {
        let radius = self.stage.scene_radius(self.options.copies, &self.camera);
        self.camera.project(point, size, radius)
    }

    pub fn width(&self) -> u32 {
        self.offscreen.width()
    }

    pub fn height(&self) -> u32 {
        self.offscreen.height()
    }

    /// With `fk_on_gpu`, the bones and joints the last frame's GPU pass wrote (those of the
    /// figures in view); waits for the GPU.
    pub fn gpu_drawn_counts(&self) -> Option<[u32; 2]> {
        let gpu_stage = self.gpu_stage.as_ref().filter(|_| self.posing().on_gpu())?;
        gpu_stage.drawn_counts(&self.gpu).ok()
    }

    /// Renders the stage at `seconds` and waits for the GPU.
    pub fn draw(&mut self, seconds: f64) -> Result<HeadlessTiming, OffscreenError> {
        self.draw_moments(Moments::At(seconds))
    }

    /// Where this frame's figures are posed (`posing::decide`): on the GPU with
    /// `fk_on_gpu`, unless GPU FK cannot run on this adapter or failed.
    pub fn posing(&self) -> Posing {
        let has_figures = !self.stage.characters.is_empty();
        posing::decide(self.fk_on_gpu, self.gpu_fk_failure.as_deref(), has_figures)
    }

    /// Poses the figures of `moments` where `posing` says: on the CPU, `Stage::build`; on
    /// the GPU, the pass that poses them and writes their instances, recorded into the
    /// encoder returned (the frame is recorded after it), with the CPU building only the
    /// overlays around them. A GPU FK failure is kept as the reason the CPU poses from then
    /// on, this frame included.
    fn pose(&mut self, moments: Moments<'_>) -> Option<wgpu::CommandEncoder> {
        if self.posing().on_gpu() {
            match self.pose_on_gpu(moments) {
                Ok(encoder) => return Some(encoder),
                Err(failure) => {
                    log::warn!("{}", Posing::CpuInstead(failure.clone()));
                    self.gpu_fk_failure = Some(failure);
                    self.gpu_stage = None;
                }
            }
        }
        match moments {
            Moments::At(seconds) => self.stage.build(seconds, &self.options, &mut self.figures),
            Moments::Strobe(strobe) => {
                self.stage
                    .build_strobe(strobe, &self.options, &mut self.figures)
            }
        }
        None
    }

    /// GPU FK's part of `pose`; the error is worded to follow "FK on the GPU".
    fn pose_on_gpu(&mut self, moments: Moments<'_>) -> Result<wgpu::CommandEncoder, String> {
        // The CPU's part: no figures, but copy 0's points (for labels, shifted as the GPU's
        // moment is), then the overlays around the GPU's figures.
        let (seconds, shift) = match moments {
            Moments::At(seconds) => {
                self.stage
                    .build_shown_positions(seconds, &self.options, &mut self.figures);
                self.stage
                    .build_overlays(seconds, &self.options, &mut self.figures);
                (seconds, Vec3::ZERO)
            }
            Moments::Strobe(strobe) => {
                let (seconds, shift) = strobe.last_moment();
                let options = &self.options;
                let figures = &mut self.figures;
                (self.stage).build_shown_positions_shifted(seconds, shift, options, figures);
                self.stage
                    .build_strobe_ghosts(strobe, &self.options, &mut self.figures);
                (seconds, shift)
            }
        };
        let gpu_stage = match &mut self.gpu_stage {
            Some(gpu_stage) => gpu_stage,
            None => {
                let made = GpuStage::new(&self.gpu, &self.stage);
                self.gpu_stage
                    .insert(made.map_err(|error| format!("cannot run: {error}"))?)
            }
        };
        let view = crate::stage::clip_from_world(
            &self.stage,
            &self.camera,
            &FrameTarget::whole(self.offscreen.width(), self.offscreen.height()),
            self.options.copies,
        );
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        let frame = GpuFrame {
            shift,
            view: Some(view),
            ..GpuFrame::at(seconds, &self.options)
        };
        gpu_stage
            .update(&self.gpu, &self.stage, &frame, &mut encoder)
            .map_err(|error| format!("failed: {error}"))?;
        Ok(encoder)
    }

    /// Poses `moments` and renders them, waiting for the GPU.
    fn draw_moments(&mut self, moments: Moments<'_>) -> Result<HeadlessTiming, OffscreenError> {
        if self.gpu.is_lost() {
            // A reset driver or removed GPU: start again on whatever adapter is there now.
            let size = (self.offscreen.width(), self.offscreen.height());
            let (gpu, renderer, offscreen) =
                Self::gpu_resources(self.preference, self.requested_samples, size.0, size.1)?;
            (self.gpu, self.renderer, self.offscreen) = (gpu, renderer, offscreen);
            self.text = None;
            self.gpu_stage = None;
            self.gpu_fk_failure = None;
        }
        let (built, drawn) = self.record_posed(moments, |frame| {
            frame
                .offscreen
                .draw_after(frame.gpu, frame.renderer, frame.compute, frame.draw)
        })?;
        let FrameTiming { encode, gpu } = drawn?;
        Ok(HeadlessTiming {
            pose_and_instances: built,
            encode,
            gpu,
        })
    }

    /// Poses the figures (`pose`), gathers the frame's draw data and hands both to `record`
    /// (draw and wait, or submit); returns how long the posing took with what `record` gave.
    fn record_posed<R>(
        &mut self,
        moments: Moments<'_>,
        record: impl FnOnce(PosedFrame<'_>) -> R,
    ) -> Result<(Duration, R), OffscreenError> {
        let started = Instant::now();
        let compute = self.pose(moments);
        let built = started.elapsed();
        let draw = frame_draw_data(
            &self.stage,
            &self.figures,
            &self.camera,
            &self.offscreen,
            &self.options,
            self.show_grid,
            self.gpu_stage.as_ref().filter(|_| compute.is_some()),
        );
        let label = match &self.label {
            Some(label) => Some((
                self.text
                    .get_or_insert_with(|| TextPainter::new(&self.gpu.device, TEXT_VIEW_FORMAT)),
                label,
            )),
            None => None,
        };
        let recorded = record(PosedFrame {
            offscreen: &mut self.offscreen,
            gpu: &self.gpu,
            renderer: &self.renderer,
            compute,
            draw: &draw,
            label,
        });
        Ok((built, recorded))
    }

    pub fn render(&mut self, seconds: f64) -> Result<Image, OffscreenError> {
        self.draw(seconds)?;
        self.finish()
    }

    /// Every moment of `strobe` in one image (`Stage::build_strobe`).
    pub fn render_strobe(&mut self, strobe: &Strobe) -> Result<Image, OffscreenError> {
        self.draw_moments(Moments::Strobe(strobe))?;
        self.finish()
    }

    /// The label over the image just drawn, then the image read back.
    fn finish(&mut self) -> Result<Image, OffscreenError> {
        if let Some(label) = &self.label {
            let painter = self
                .text
                .get_or_insert_with(|| TextPainter::new(&self.gpu.device, TEXT_VIEW_FORMAT));
            self.offscreen.draw_label(&self.gpu, painter, label)?;
        }
        self.offscreen.read(&self.gpu)
    }

    /// A readback buffer of the image's size, for `submit`.
    pub fn new_readback(&self) -> Readback {
        self.offscreen.new_readback(&self.gpu)
    }

    /// Renders the stage at `seconds` (with the label, if any) into `readback` without waiting
    /// for the GPU, so that several frames can be in flight (the export's pipeline); `wait`
    /// finishes each.
    pub fn submit(
        &mut self,
        seconds: f64,
        readback: &Readback,
    ) -> Result<PendingRead, OffscreenError> {
        if self.gpu.is_lost() {
            // Unlike `draw`, no recovery: the readback buffers in flight belong to the lost
            // device.
            return Err(OffscreenError::Gpu("the GPU device was lost".into()));
        }
        let (_, pending) = self.record_posed(Moments::At(seconds), |frame| {
            frame.offscreen.submit(
                frame.gpu,
                frame.renderer,
                frame.compute,
                frame.draw,
                frame.label,
                readback,
            )
        })?;
        Ok(pending)
    }

    /// Waits for a frame `submit` started and returns its image, in `pixels` (any contents;
    /// `Vec::new()` or a spent image's buffer).
    pub fn wait(
        &self,
        readback: &Readback,
        pending: PendingRead,
        pixels: Vec<u8>,
    ) -> Result<Image, OffscreenError> {
        let image = readback.wait_into(&self.gpu, pending, pixels)?;
        match self.gpu.take_error() {
            Some(error) => Err(OffscreenError::Gpu(error)),
            None => Ok(image),
        }
    }
}

/// A posed frame, ready to record: the target, the GPU FK pass that posed it (if it was
/// posed there), what it draws, and the label with its painter.
struct PosedFrame<'a> {
    offscreen: &'a mut Offscreen,
    gpu: &'a Gpu,
    renderer: &'a SceneRenderer,
    compute: Option<wgpu::CommandEncoder>,
    draw: &'a DrawData<'a>,
    label: Option<(&'a mut TextPainter, &'a Label)>,
}

/// The stage's last build as a frame of the whole offscreen target: `stage::draw_data`, the
/// one frame path, with the figures `gpu_stage` posed if it posed them, else the stage's.
fn frame_draw_data<'a>(
    stage: &'a Stage,
    built: &'a Figures,
    camera: &OrbitCamera,
    offscreen: &Offscreen,
    options: &StageOptions,
    show_grid: bool,
    gpu_stage: Option<&'a GpuStage>,
) -> DrawData<'a> {
    let figures = match gpu_stage {
        Some(gpu_stage) => gpu_stage.posed(stage, options),
        None => PosedFigures::Cpu,
    };
    draw_data(
        stage,
        built,
        figures,
        camera,
        FrameTarget::whole(offscreen.width(), offscreen.height()),
        &FrameSettings {
            copies: options.copies,
            look: options.look,
            show_grid,
            only: None,
        },
    )
}
