#include "glint/render/gbuffer_readback.h"

#include "glint/render/gl_error.h"

namespace glint::render {

namespace {

std::size_t total_bytes(int width, int height) {
    std::size_t bytes = 0;
    for (const GBufferChannel& c : kGBufferChannels) bytes += channel_bytes(c, width, height);
    return bytes;
}

// Reads every channel of `gbuffer`, packed one after the other from `base` (see read_channel).
void read_channels(const GBuffer& gbuffer, std::uintptr_t base) {
    std::size_t offset = 0;
    for (std::size_t i = 0; i < kGBufferChannels.size(); ++i) {
        read_channel(gbuffer, i, base + offset);
        offset += channel_bytes(kGBufferChannels[i], gbuffer.width(), gbuffer.height());
    }
}

GBufferView make_view(int width, int height, const std::uint8_t* data) {
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    const auto* normals = reinterpret_cast<const std::uint16_t*>(data);
    const auto* positions = reinterpret_cast<const std::uint16_t*>(
        data + channel_bytes(kGBufferChannels[kNormalChannel], width, height));
    return {width, height, {normals, pixels * 4}, {positions, pixels * 3}};
}

}  // namespace

GBufferReadback::~GBufferReadback() { release(); }

const ReadbackFrame& GBufferReadback::read(const GBuffer& gbuffer, const Camera& camera) {
    release();
    return use_pbo_ ? read_pbo(gbuffer, camera) : read_blocking(gbuffer, camera);
}

const ReadbackFrame& GBufferReadback::read_blocking(const GBuffer& gbuffer,
                                                    const Camera& camera) {
    client_.resize(total_bytes(gbuffer.width(), gbuffer.height()));
    read_channels(gbuffer, reinterpret_cast<std::uintptr_t>(client_.data()));
    check_gl("reading the G-buffer back");
    frame_.view = make_view(gbuffer.width(), gbuffer.height(), client_.data());
    frame_.camera = camera;
    return frame_;
}

const ReadbackFrame& GBufferReadback::read_pbo(const GBuffer& gbuffer, const Camera& camera) {
    const int w = gbuffer.width(), h = gbuffer.height();
    const std::size_t bytes = total_bytes(w, h);

    // Start this frame's copy into the next slot; it returns before the copy is done.
    Slot& current = slots_[next_slot_];
    next_slot_ = (next_slot_ + 1) % slots_.size();
    Slot& previous = slots_[next_slot_];
    if (current.width != w || current.height != h || !current.pbo) {
        current.pbo = Buffer::create();
        glNamedBufferStorage(current.pbo.id(), static_cast<GLsizeiptr>(bytes), nullptr,
                             GL_MAP_READ_BIT | GL_CLIENT_STORAGE_BIT);
        current.width = w;
        current.height = h;
    }
    glBindBuffer(GL_PIXEL_PACK_BUFFER, current.pbo.id());
    read_channels(gbuffer, 0);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    current.fence = FenceSync::insert();
    current.camera = camera;
    current.filled = true;
    check_gl("starting the G-buffer copy into a pixel buffer");

    // Trace the previous frame's G-buffer if it has this size; else wait for this frame's.
    const bool have_previous = previous.filled && previous.width == w && previous.height == h;
    Slot& source = have_previous ? previous : current;
    if (source.fence) {  // already waited for when this slot was traced before
        GLenum status;
        do {
            status = glClientWaitSync(source.fence.get(), GL_SYNC_FLUSH_COMMANDS_BIT,
                                      1'000'000'000);
        } while (status == GL_TIMEOUT_EXPIRED);
        if (status == GL_WAIT_FAILED) throw GlError("waiting for the G-buffer copy failed");
        source.fence.reset();
    }
    const void* data = glMapNamedBufferRange(source.pbo.id(), 0, static_cast<GLsizeiptr>(bytes),
                                             GL_MAP_READ_BIT);
    if (!data) throw GlError("cannot map the G-buffer's pixel buffer");
    mapped_ = &source;
    frame_.view = make_view(w, h, static_cast<const std::uint8_t*>(data));
    frame_.camera = source.camera;
    return frame_;
}

void GBufferReadback::release() {
    if (!mapped_) return;
    glUnmapNamedBuffer(mapped_->pbo.id());
    mapped_ = nullptr;
}

}  // namespace glint::render
