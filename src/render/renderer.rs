//! Long-lived GPU objects (pipelines, uniform buffer, depth and multisample
//! targets) and the one `render` function that draws a frame into any texture
//! view: the window's surface or an offscreen texture. With 4× MSAA it is the
//! beautiful mode of the window and the documentation; with 1 sample, the
//! deterministic mode of the tests (both are deterministic on one machine).

use bytemuck::Zeroable;
use wgpu::util::DeviceExt;

use super::camera::Camera;
use super::draw_data::{DrawData, Globals};
use super::mesh::{FrameData, Vertex};
use super::shaders::SCENE_WGSL;

/// Depth buffer format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Pipelines and buffers for drawing beam scenes into one colour format.
#[derive(Debug)]
pub struct Renderer {
    format: wgpu::TextureFormat,
    samples: u32,
    tri_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    overlay_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// The vertex buffers, grown as needed and reused frame to frame.
    buffers: [Option<(wgpu::Buffer, usize)>; 4],
    /// Depth (and, with MSAA, the multisampled colour) target of the current size.
    targets: Option<(wgpu::TextureView, Option<wgpu::TextureView>, (u32, u32))>,
}

impl Renderer {
    /// Creates the pipelines for targets of `format`, single-sampled.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        Self::with_samples(device, format, 1)
    }

    /// Creates the pipelines with `samples` per pixel (1 or 4; WebGPU guarantees 4×
    /// for the 8-bit colour formats).
    pub fn with_samples(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Self {
        let samples = if samples >= 4 { 4 } else { 1 };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let (globals, bgl, bind_group) = globals_binding(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene pipeline layout"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let make = |topology, entry, depth_write, compare, blend, label| {
            let pass = Pass {
                topology,
                entry,
                depth_write,
                compare,
                blend,
                label,
            };
            pipeline(device, (&layout, &module), (format, samples), pass)
        };
        use wgpu::CompareFunction as Cmp;
        use wgpu::PrimitiveTopology as Topo;
        let alpha = Some(wgpu::BlendState::ALPHA_BLENDING);
        let tri_pipeline = make(
            Topo::TriangleList,
            "vs_main",
            true,
            Cmp::LessEqual,
            None,
            "scene triangles",
        );
        let ghost_pipeline = make(
            Topo::TriangleList,
            "vs_main",
            false,
            Cmp::LessEqual,
            alpha,
            "ghost triangles",
        );
        let line_pipeline = make(
            Topo::LineList,
            "vs_main",
            true,
            Cmp::LessEqual,
            None,
            "scene lines",
        );
        let overlay_pipeline = make(
            Topo::TriangleList,
            "vs_overlay",
            false,
            Cmp::Always,
            None,
            "overlay",
        );
        Self {
            format,
            samples,
            tri_pipeline,
            ghost_pipeline,
            line_pipeline,
            overlay_pipeline,
            globals,
            bind_group,
            buffers: [None, None, None, None],
            targets: None,
        }
    }

    /// The colour format this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    fn upload_vertices(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        slot: &mut Option<(wgpu::Buffer, usize)>,
        data: &[Vertex],
        label: &str,
    ) {
        let bytes = bytemuck::cast_slice(data);
        let need = bytes.len().max(64);
        match slot {
            Some((buf, cap)) if *cap >= need => queue.write_buffer(buf, 0, bytes),
            _ => {
                let cap = need.next_power_of_two();
                let buf = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: cap as u64,
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&buf, 0, bytes);
                *slot = Some((buf, cap));
            }
        }
    }

    /// Samples per pixel (1 or 4).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Fills `draw` with `frame` seen by `camera` for a target of `size` px
    /// of this renderer's format: CPU work only (`DrawData::fill`).
    pub fn draw_data(
        &self,
        draw: &mut DrawData,
        frame: &FrameData,
        camera: &Camera,
        size: (u32, u32),
    ) {
        draw.fill(frame, camera, size, self.format.is_srgb());
    }

    /// Sends `draw` to the GPU: its vertices and uniforms, and depth (and
    /// multisample) targets of its size.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, draw: &DrawData) {
        let lists: [(&[Vertex], &str); 4] = [
            (&draw.mesh.tris, "scene triangles"),
            (&draw.mesh.ghost_tris, "ghost triangles"),
            (&draw.mesh.lines, "scene lines"),
            (&draw.mesh.overlay, "overlay"),
        ];
        for (slot, (data, label)) in self.buffers.iter_mut().zip(lists) {
            Self::upload_vertices(device, queue, slot, data, label);
        }
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&draw.globals));
        let size = draw.size;
        if self.targets.as_ref().map(|t| t.2) != Some(size) {
            let texture = |format, label| {
                device
                    .create_texture(&wgpu::TextureDescriptor {
                        label: Some(label),
                        size: wgpu::Extent3d {
                            width: size.0,
                            height: size.1,
                            depth_or_array_layers: 1,
                        },
                        mip_level_count: 1,
                        sample_count: self.samples,
                        dimension: wgpu::TextureDimension::D2,
                        format,
                        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                        view_formats: &[],
                    })
                    .create_view(&Default::default())
            };
            let depth = texture(DEPTH_FORMAT, "scene depth");
            let msaa = (self.samples > 1).then(|| texture(self.format, "scene msaa colour"));
            self.targets = Some((depth, msaa, size));
        }
    }

    /// Draws `draw` (uploaded) into `target`, cleared to `clear` (the
    /// frame's background).
    pub fn render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        draw: &DrawData,
        clear: [f32; 3],
    ) {
        let Some((depth, msaa, _)) = &self.targets else {
            return;
        };
        // with MSAA, draw into the multisampled texture and resolve into the target
        // a plain 8-bit target stores what it is given: the clear colour goes encoded
        let clear = if self.format.is_srgb() {
            clear
        } else {
            clear.map(super::colormap::srgb_from_linear)
        };
        let (view, resolve_target) = match msaa {
            Some(m) => (m, Some(target)),
            None => (target, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: clear[0] as f64,
                        g: clear[1] as f64,
                        b: clear[2] as f64,
                        a: 1.0,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        let counts = [
            draw.mesh.tris.len(),
            draw.mesh.ghost_tris.len(),
            draw.mesh.lines.len(),
            draw.mesh.overlay.len(),
        ];
        // opaque first, then lines, then the translucent ghosts, then the overlay on top
        let order = [
            (2usize, &self.line_pipeline),
            (0, &self.tri_pipeline),
            (1, &self.ghost_pipeline),
            (3, &self.overlay_pipeline),
        ];
        for (i, pipeline) in order {
            if let (Some((buf, _)), n) = (&self.buffers[i], counts[i])
                && n > 0
            {
                pass.set_pipeline(pipeline);
                pass.set_vertex_buffer(0, buf.slice(..));
                pass.draw(0..n as u32, 0..1);
            }
        }
    }
}
/// The scene's uniform buffer of `Globals`, its layout and bind group.
fn globals_binding(
    device: &wgpu::Device,
) -> (wgpu::Buffer, wgpu::BindGroupLayout, wgpu::BindGroup) {
    let globals = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("scene globals"),
        contents: bytemuck::bytes_of(&Globals::zeroed()),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    });
    let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("scene globals layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene globals bind group"),
        layout: &bgl,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: globals.as_entire_binding(),
        }],
    });
    (globals, bgl, bind_group)
}

/// What sets one of the scene's pipelines apart: its primitives, vertex
/// entry point, depth test and write, blending and name.
struct Pass<'a> {
    topology: wgpu::PrimitiveTopology,
    entry: &'a str,
    depth_write: bool,
    compare: wgpu::CompareFunction,
    blend: Option<wgpu::BlendState>,
    label: &'a str,
}

/// A pipeline of scene.wgsl (`module`, on `layout`) drawing `Vertex`es into
/// `format` at `samples` per pixel, with the depth buffer.
fn pipeline(
    device: &wgpu::Device,
    (layout, module): (&wgpu::PipelineLayout, &wgpu::ShaderModule),
    (format, samples): (wgpu::TextureFormat, u32),
    pass: Pass,
) -> wgpu::RenderPipeline {
    let attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(pass.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(pass.entry),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attrs,
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: pass.topology,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(pass.depth_write),
            depth_compare: Some(pass.compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: pass.blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
