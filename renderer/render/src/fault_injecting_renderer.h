#pragma once
// FaultInjectingRenderer: the Vulkan renderer wrapped for tests, arming a test's faults in
// the renderer's vk::Context, where the Vulkan call meets them.
#include <memory>

#include "sylva/frame/fault_injection.h"
#include "sylva/render/forest_renderer.h"

namespace sylva::render {

class FaultInjectingRenderer final : public frame::Renderer, public frame::FaultInjection {
public:
    explicit FaultInjectingRenderer(std::unique_ptr<ForestRenderer> inner) : inner_(std::move(inner)) {}

    const frame::DeviceCaps& caps() const override { return inner_->caps(); }
    const frame::BarkCatalogue& bark() const override { return inner_->bark(); }
    std::uint32_t leaf_triangles() const override { return inner_->leaf_triangles(); }
    float cloud_radius() const override { return inner_->cloud_radius(); }
    const model::Foliage* foliage() const override { return inner_->foliage(); }
    const texture::BarkLibrary* bark_library() const override { return inner_->bark_library(); }
    frame::RenderedImage render(const model::FrameInstances& frame, const frame::FrameParams& params, frame::FrameStats& stats) override {
        return inner_->render(frame, params, stats);
    }
    void prepare_bark() override { inner_->prepare_bark(); }

    void arm_fault(frame::Fault fault) override;
    void clear_fault() override { inner_->context().clear_fault(); }
    bool fault_armed() const override { return inner_->context().fault_armed(); }
    std::uint64_t faults_fired() const override { return inner_->context().faults_fired(); }

private:
    std::unique_ptr<ForestRenderer> inner_;
};

}  // namespace sylva::render
