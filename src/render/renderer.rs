//! Long-lived GPU objects (pipelines, uniform buffer, depth target) and the one
//! `render` function that draws a frame into any texture view: the window's
//! surface or an offscreen texture.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use super::SCENE_WGSL;
use super::camera::Camera;
use super::mesh::{FrameData, Vertex, build_frame};

/// Depth buffer format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The scene shader's uniforms.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    /// clip_from_world, column-major.
    view_proj: [[f32; 4]; 4],
    /// Direction towards the key light (w = 0).
    light_dir: [f32; 4],
    /// Camera position (w = 1).
    eye: [f32; 4],
}

/// Pipelines and buffers for drawing beam scenes into one colour format.
#[derive(Debug)]
pub struct Renderer {
    format: wgpu::TextureFormat,
    tri_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    tri_buffer: Option<(wgpu::Buffer, usize)>,
    line_buffer: Option<(wgpu::Buffer, usize)>,
    depth: Option<(wgpu::TextureView, (u32, u32))>,
    tris: Vec<Vertex>,
    lines: Vec<Vertex>,
}

impl Renderer {
    /// Creates the pipelines for targets of `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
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
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene pipeline layout"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3];
        let make = |topology, label| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attrs,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let tri_pipeline = make(wgpu::PrimitiveTopology::TriangleList, "scene triangles");
        let line_pipeline = make(wgpu::PrimitiveTopology::LineList, "scene lines");
        Self {
            format,
            tri_pipeline,
            line_pipeline,
            globals,
            bind_group,
            tri_buffer: None,
            line_buffer: None,
            depth: None,
            tris: Vec::new(),
            lines: Vec::new(),
        }
    }

    /// The colour format this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    fn upload(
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

    /// Builds and uploads the frame's vertices (the per-frame CPU work).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &FrameData,
        camera: &Camera,
        size: (u32, u32),
    ) {
        build_frame(frame, &mut self.tris, &mut self.lines);
        Self::upload(
            device,
            queue,
            &mut self.tri_buffer,
            &self.tris,
            "scene triangles",
        );
        Self::upload(
            device,
            queue,
            &mut self.line_buffer,
            &self.lines,
            "scene lines",
        );
        let eye = camera.eye();
        let g = Globals {
            view_proj: camera
                .view_proj(size.0 as f32 / size.1 as f32)
                .to_cols_array_2d(),
            light_dir: [0.35, -0.55, 0.75, 0.0],
            eye: [eye.x, eye.y, eye.z, 1.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));
        if self.depth.as_ref().map(|d| d.1) != Some(size) {
            let tex = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("scene depth"),
                size: wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            });
            self.depth = Some((tex.create_view(&Default::default()), size));
        }
    }

    /// Draws the prepared frame into `target` (cleared to the frame's background).
    pub fn render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        clear: [f32; 3],
    ) {
        let Some((depth, _)) = &self.depth else {
            return;
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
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
        if let Some((buf, _)) = &self.line_buffer {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, buf.slice(..));
            pass.draw(0..self.lines.len() as u32, 0..1);
        }
        if let Some((buf, _)) = &self.tri_buffer {
            pass.set_pipeline(&self.tri_pipeline);
            pass.set_vertex_buffer(0, buf.slice(..));
            pass.draw(0..self.tris.len() as u32, 0..1);
        }
    }
}
