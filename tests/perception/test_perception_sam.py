"""The SAM hook: a local checkpoint plugs in as the mask refiner; a missing one is a clear error.

The checkpoint here is a tiny randomly initialised SAM saved to a temporary directory (no weights
exist on this machine and nothing may be downloaded), so this checks the plumbing and the
geometric veto, not SAM's mask quality."""

from __future__ import annotations

import numpy as np
import pytest
from perception_synthetic import intrinsics, random_boxes, render, task_camera_pose

from hiviscont.perception.segmenter import TableSegmenter, make_segmenter


@pytest.fixture(scope="module")
def tiny_sam_dir(tmp_path_factory):
    torch = pytest.importorskip("torch")
    transformers = pytest.importorskip("transformers")
    torch.manual_seed(0)
    config = transformers.SamConfig(
        vision_config=dict(hidden_size=32, num_hidden_layers=2, num_attention_heads=2, mlp_dim=64,
                           global_attn_indexes=[1], output_channels=32, window_size=7, num_pos_feats=16),
        prompt_encoder_config=dict(hidden_size=32, image_embedding_size=64, mask_input_channels=4),
        mask_decoder_config=dict(hidden_size=32, mlp_dim=64, num_hidden_layers=2, num_attention_heads=2,
                                 iou_head_hidden_dim=32))
    directory = tmp_path_factory.mktemp("tiny_sam")
    transformers.SamModel(config).save_pretrained(directory)
    from transformers.models.sam import SamImageProcessorPil
    transformers.SamProcessor(image_processor=SamImageProcessorPil()).save_pretrained(directory)
    return directory


def test_missing_checkpoint_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothing is downloaded"):
        make_segmenter("sam", model_dir=tmp_path / "no_such_checkpoint")
    with pytest.raises(ValueError, match="model_dir"):
        make_segmenter("sam")


def test_local_sam_checkpoint_refines_masks_under_the_geometric_veto(tiny_sam_dir):
    import torch
    torch.set_num_threads(1)
    cam, pose = intrinsics(), task_camera_pose()
    boxes = random_boxes(np.random.default_rng(4), 3, (0.45, 0.22), (0.30, 0.30))
    rgb, depth, _ = render(boxes, pose, cam)
    plain = TableSegmenter().segment(rgb, depth, cam, pose)
    segmenter = make_segmenter("sam", model_dir=tiny_sam_dir)
    detections = segmenter.segment(rgb, depth, cam, pose)
    assert len(detections) == len(plain) == len(boxes)
    for det, reference in zip(detections, plain):
        assert det.mask.shape == rgb.shape[:2] and det.mask.dtype == bool and det.mask.any()
        # An untrained model disagrees with the depth masks, so the veto keeps the geometry's own.
        x0, y0, x1, y1 = det.bbox_xyxy
        assert x1 > x0 and y1 > y0
        np.testing.assert_allclose(det.centroid_base, reference.centroid_base)
        union = (det.mask | reference.mask).sum()
        assert (det.mask & reference.mask).sum() / union >= 0.5
