#include "overlay.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

namespace glint::app {

Overlay::Overlay(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 450 core");
}

Overlay::~Overlay() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

bool Overlay::wants_mouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool Overlay::wants_keyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

void Overlay::draw(const OverlayInfo& info) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.7f);
    ImGui::Begin("Glint", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    const render::FrameTimings& t = *info.timings;
    const render::RenderOptions& o = *info.options;
    ImGui::Text("%s   %.1f fps   %.1f ms", info.scene.c_str(), info.fps, t.frame_ms);
    const double trace_ms = t.cpu_ms[static_cast<std::size_t>(render::Stage::trace)];
    ImGui::Text("%zu reflection rays/frame   %.2f Mrays/s", t.reflection_rays,
                trace_ms > 0 ? static_cast<double>(t.reflection_rays) / (trace_ms * 1e3) : 0.0);
    ImGui::Text("threads %zu   isa %s", info.threads, info.isa.c_str());
    ImGui::Separator();
    if (ImGui::BeginTable("stages", 3)) {
        ImGui::TableSetupColumn("stage");
        ImGui::TableSetupColumn("CPU ms");
        ImGui::TableSetupColumn("GPU ms");
        ImGui::TableHeadersRow();
        for (std::size_t s = 0; s < render::kStageCount; ++s) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(render::stage_name(static_cast<render::Stage>(s)));
            ImGui::TableNextColumn();
            ImGui::Text("%.2f", t.cpu_ms[s]);
            ImGui::TableNextColumn();
            if (t.gpu_ms[s] >= 0) ImGui::Text("%.2f", t.gpu_ms[s]);
        }
        ImGui::EndTable();
    }
    ImGui::Separator();
    ImGui::Text("[P] PBO %s  [I] interlace %d  [G] G-buffer %.2f", o.use_pbo ? "on" : "off",
                o.interlace, static_cast<double>(o.gbuffer_scale));
    ImGui::Text("[B] bounces %d  [Space] animation %s (%s)", o.bounces, info.paused ? "paused" : "running",
                info.animation.c_str());
    ImGui::TextUnformatted("[C] print camera  [F2] screenshot  [H] hide  [Esc] quit");
    ImGui::TextUnformatted("drag: orbit (left), look (right); WASD QE move; +/- speed");
    ImGui::End();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace glint::app
