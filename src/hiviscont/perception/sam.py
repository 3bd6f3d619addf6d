"""A SAM-style mask refiner for TableSegmenter, from a local checkpoint only.

The paper segments with SAM. Where a SAM checkpoint in transformers format (config.json,
model.safetensors and the processor's JSON) exists on disk, SamBoxRefiner prompts it with each
object's box from the depth segmentation and returns its masks. Nothing is downloaded: loading
uses local_files_only, and a missing directory is a clear error. Geometry keeps the last word: a
SAM mask that disagrees with the depth mask (IoU below min_agreement) is replaced by the depth
mask, and SAM's mask is clipped to the prompt box grown by a margin.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


class SamBoxRefiner:
    def __init__(self, model_dir: Path | str, min_agreement: float = 0.5, box_margin_px: int = 6,
                 device: str = "cpu"):
        model_dir = Path(model_dir)
        if not (model_dir / "config.json").is_file():
            raise FileNotFoundError(
                f"no SAM checkpoint at {model_dir} (expected config.json and model weights in transformers "
                f"format); nothing is downloaded, so put a checkpoint there or use the 'table' segmenter")
        import torch
        from transformers import SamModel, SamProcessor

        self._torch = torch
        self.model = SamModel.from_pretrained(model_dir, local_files_only=True).to(device).eval()
        self.processor = SamProcessor.from_pretrained(model_dir, local_files_only=True)
        self.device = device
        self.min_agreement = min_agreement
        self.box_margin_px = box_margin_px

    def refine(self, rgb: np.ndarray, boxes_xyxy: list[tuple[int, int, int, int]],
               coarse_masks: list[np.ndarray]) -> list[np.ndarray]:
        if not boxes_xyxy:
            return []
        torch = self._torch
        boxes = [[float(x0), float(y0), float(x1 - 1), float(y1 - 1)] for x0, y0, x1, y1 in boxes_xyxy]
        inputs = self.processor(images=rgb, input_boxes=[boxes], return_tensors="pt").to(self.device)
        with torch.no_grad():
            outputs = self.model(**inputs, multimask_output=False)
        masks = self.processor.image_processor.post_process_masks(
            outputs.pred_masks.cpu(), inputs["original_sizes"].cpu(), inputs["reshaped_input_sizes"].cpu())[0]
        height, width = rgb.shape[:2]
        refined = []
        for mask, box, coarse in zip(masks, boxes_xyxy, coarse_masks):
            candidate = mask[0].numpy().astype(bool)
            x0, y0, x1, y1 = box
            m = self.box_margin_px
            window = np.zeros((height, width), dtype=bool)
            window[max(0, y0 - m):min(height, y1 + m), max(0, x0 - m):min(width, x1 + m)] = True
            candidate &= window
            union = (candidate | coarse).sum()
            agreement = (candidate & coarse).sum() / union if union else 0.0
            refined.append(candidate if agreement >= self.min_agreement else coarse)
        return refined
