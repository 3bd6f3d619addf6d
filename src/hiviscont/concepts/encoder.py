"""Visual encoder: a ResNet over the six-channel crop pair, then a linear map to the box centre.

Trained from scratch (no downloads). `resnet34` is the paper's backbone; `resnet34_half` keeps its
depth at half its width (the `paper` configuration on this 2-core machine), `resnet34_narrow` at a
quarter (`paper` until session 12); `resnet10_small`
(one basic block per stage, narrow) is the choice for the demo, and `resnet10_tiny` for tests.
`colour_statistics` adds fixed colour features of the masked object to the head's input (`paper`).
Input: hiviscont.perception.crops.CropPair.six_channel() arrays, (6, S, S) float in [0, 1].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn
from transformers import ResNetConfig, ResNetModel

from hiviscont.concepts.box import CENTRE_LIMIT, EMBEDDING_DIM

BACKBONES: dict[str, dict] = {
    "resnet34": {"depths": [3, 4, 6, 3], "hidden_sizes": [64, 128, 256, 512], "embedding_size": 64},
    # ResNet-34's depth (3-4-6-3 basic blocks) at a quarter of its width: 1.3 M parameters (full
    # width: 0.30 s per batch of 10 at 32 px on one core of a 2-core CPU)
    "resnet34_narrow": {"depths": [3, 4, 6, 3], "hidden_sizes": [16, 32, 64, 128], "embedding_size": 16},
    # at half width: 5.4 M parameters, about 2.5 times the narrow one's time per batch on one core;
    # the `paper` configuration's trade-off
    "resnet34_half": {"depths": [3, 4, 6, 3], "hidden_sizes": [32, 64, 128, 256], "embedding_size": 32},
    "resnet18": {"depths": [2, 2, 2, 2], "hidden_sizes": [64, 128, 256, 512], "embedding_size": 64},
    "resnet10_small": {"depths": [1, 1, 1, 1], "hidden_sizes": [16, 32, 64, 128], "embedding_size": 16},
    "resnet10_tiny": {"depths": [1, 1, 1, 1], "hidden_sizes": [8, 16, 32, 64], "embedding_size": 8},
}


@dataclass(frozen=True)
class EncoderConfig:
    backbone: str = "resnet10_small"
    image_size: int = 64
    dim: int = EMBEDDING_DIM
    extra: dict = field(default_factory=dict)
    # Colour statistics of the masked object (mean and spread of its RGB, its mean chromaticity and a
    # coarse 3x3x3 RGB histogram) fed to the head beside the backbone's pooled features. A from-scratch
    # backbone trained by QA on five colours keeps only what tells those five apart, and puts a sixth
    # it never saw (a test colour) among them; an ImageNet-pretrained one, the paper's, keeps colour.
    # The value scales the statistics (0: off): at 1 their share of the head's initial output is small
    # next to the pooled features'.
    colour_statistics: float = 0.0
    # With colour statistics: the last `colour_dims` of the box dimensions come from a linear map of the
    # statistics alone, the others from the backbone's features alone (0: one head over both, every
    # dimension mixing them). A colour box can then be tight in those dimensions and loose in the
    # rest, an affordance box the other way round.
    colour_dims: int = 0
    # Shape and shading statistics of the masked object (its silhouette's fill, extent and elongation;
    # the gradient, Laplacian and orientation coherence of its brightness; a histogram of brightness
    # relative to its mean), scaled by this value (0: off), fed to the head like the colour statistics.
    # They are colour-invariant: a stepped curve block keeps its high Laplacian energy when its colour,
    # or its whole shape class, was never in stage 1, where a from-scratch backbone puts it among the
    # flat-faced blocks of its footprint.
    shape_statistics: float = 0.0
    # Outside training, an object's box centre is the mean of the centres of its crop pair and of
    # their mirror image (false: the crop alone). A mirrored view is a view of the same object from the
    # mirrored side; averaging the two takes out what of the centre depends on which side the
    # camera was on, which is noise to a one-shot box learnt from that one view.
    mirror_average: bool = False


HISTOGRAM_BINS = 3  # per channel: 27 RGB cells
COLOUR_STATISTICS = 3 + 3 + 3 + HISTOGRAM_BINS ** 3


def object_colour_statistics(images: torch.Tensor) -> torch.Tensor:
    """(N, 6, S, S) crops -> (N, COLOUR_STATISTICS): the masked object's (channels 0-2, zero off the
    object) mean RGB, its RGB standard deviation, mean chromaticity rgb / (r + g + b), and the share of
    its pixels in each cell of a 3x3x3 RGB grid. A crop without object pixels gives zeros."""
    obj = images[:, :3]
    mask = (obj.amax(dim=1) > 0).float()  # (N, S, S)
    count = mask.sum(dim=(1, 2)).clamp_min(1.0)[:, None]
    mean = (obj * mask[:, None]).sum(dim=(2, 3)) / count
    spread = (((obj - mean[:, :, None, None]) ** 2 * mask[:, None]).sum(dim=(2, 3)) / count).sqrt()
    chroma = obj / obj.sum(dim=1, keepdim=True).clamp_min(1e-3)
    chromaticity = (chroma * mask[:, None]).sum(dim=(2, 3)) / count
    cell = (obj.clamp(0, 1 - 1e-6) * HISTOGRAM_BINS).long()  # (N, 3, S, S)
    index = (cell[:, 0] * HISTOGRAM_BINS + cell[:, 1]) * HISTOGRAM_BINS + cell[:, 2]
    histogram = torch.zeros(images.shape[0], HISTOGRAM_BINS ** 3, dtype=images.dtype, device=images.device)
    histogram.scatter_add_(1, index.flatten(1), mask.flatten(1))
    return torch.cat([mean, spread, chromaticity, histogram / count], dim=1)


# brightness relative to the object's mean: shadowed faces, lit faces and highlights
RELATIVE_BRIGHTNESS_EDGES = (0.6, 0.85, 1.15, 1.4)
SHAPE_STATISTICS = 7 + len(RELATIVE_BRIGHTNESS_EDGES) + 1
# the gradient and Laplacian of relative brightness are ~0.05-0.2 on 48 px crops: brought to the
# others' unit range so that one weight scales them all
GRADIENT_SCALE = 5.0


def _eroded(mask: torch.Tensor) -> torch.Tensor:
    """(N, S, S) 0/1 mask -> pixels whose 3x3 neighbourhood is all inside (off the silhouette's edge)."""
    return -nn.functional.max_pool2d(-mask[:, None], 3, stride=1, padding=1)[:, 0]


def object_shape_statistics(images: torch.Tensor) -> torch.Tensor:
    """(N, 6, S, S) crops -> (N, SHAPE_STATISTICS), from the masked object (channels 0-2, zero off it):
    the silhouette's share of the crop, its share of its own bounding box, the square root of the
    ratio of its second moments (1: round or square, small: elongated), their trace (x4, in crop
    units); on the brightness L / mean(L) inside the eroded silhouette: the mean absolute gradient
    and Laplacian (x GRADIENT_SCALE), the coherence of the gradient's orientation (structure tensor:
    1 for parallel stripes, 0 for none); and the share of the object's pixels in each relative
    brightness bin. A crop without object pixels gives zeros."""
    obj = images[:, :3]
    mask = (obj.amax(dim=1) > 0).to(images.dtype)  # (N, S, S)
    side = mask.shape[-1]
    count = mask.sum(dim=(1, 2)).clamp_min(1.0)
    brightness = obj.mean(dim=1)
    relative = brightness / ((brightness * mask).sum(dim=(1, 2)) / count).clamp_min(1e-3)[:, None, None]
    # central differences and the 4-neighbour Laplacian, zero on the crop's border
    grad_x = torch.zeros_like(relative)
    grad_y = torch.zeros_like(relative)
    laplacian = torch.zeros_like(relative)
    grad_x[:, :, 1:-1] = (relative[:, :, 2:] - relative[:, :, :-2]) / 2
    grad_y[:, 1:-1] = (relative[:, 2:] - relative[:, :-2]) / 2
    laplacian[:, 1:-1, 1:-1] = (4 * relative[:, 1:-1, 1:-1] - relative[:, 2:, 1:-1] - relative[:, :-2, 1:-1]
                                - relative[:, 1:-1, 2:] - relative[:, 1:-1, :-2])
    inner = _eroded(mask)  # one pixel in: the gradient sees no silhouette edge
    inner_twice = _eroded(inner)  # two: neither does the Laplacian
    gradient = ((grad_x.abs() + grad_y.abs()) * inner).sum(dim=(1, 2)) / inner.sum(dim=(1, 2)).clamp_min(1.0)
    curvature = (laplacian.abs() * inner_twice).sum(dim=(1, 2)) / inner_twice.sum(dim=(1, 2)).clamp_min(1.0)
    jxx, jyy = (grad_x ** 2 * inner).sum(dim=(1, 2)), (grad_y ** 2 * inner).sum(dim=(1, 2))
    jxy = (grad_x * grad_y * inner).sum(dim=(1, 2))
    coherence = ((jxx - jyy) ** 2 + 4 * jxy ** 2).sqrt() / (jxx + jyy).clamp_min(1e-6)
    coords = torch.arange(side, dtype=images.dtype, device=images.device) / side
    ys, xs = coords[:, None].expand(side, side), coords[None, :].expand(side, side)
    mean_y, mean_x = (mask * ys).sum(dim=(1, 2)) / count, (mask * xs).sum(dim=(1, 2)) / count
    dy, dx = ys - mean_y[:, None, None], xs - mean_x[:, None, None]
    cyy, cxx = (mask * dy ** 2).sum(dim=(1, 2)) / count, (mask * dx ** 2).sum(dim=(1, 2)) / count
    cxy = (mask * dx * dy).sum(dim=(1, 2)) / count
    trace = cxx + cyy
    half_gap = ((cxx - cyy) ** 2 / 4 + cxy ** 2).sqrt()
    elongation = ((trace / 2 - half_gap).clamp_min(0.0) / (trace / 2 + half_gap).clamp_min(1e-9)).sqrt()
    rows = (mask.amax(dim=2) > 0).to(images.dtype).sum(dim=1)
    cols = (mask.amax(dim=1) > 0).to(images.dtype).sum(dim=1)
    extent = count / (rows * cols).clamp_min(1.0)
    edges = (-float("inf"), *RELATIVE_BRIGHTNESS_EDGES, float("inf"))
    bins = [((relative >= low) & (relative < high)).to(images.dtype) * mask for low, high in zip(edges, edges[1:])]
    histogram = torch.stack([b.sum(dim=(1, 2)) for b in bins], dim=1) / count[:, None]
    present = (mask.sum(dim=(1, 2)) > 0).to(images.dtype)[:, None]
    first = torch.stack([count / side ** 2, extent, elongation, 4 * trace, GRADIENT_SCALE * gradient,
                         GRADIENT_SCALE * curvature, coherence], dim=1)
    return torch.cat([first, histogram], dim=1) * present


class VisualEncoder(nn.Module):
    def __init__(self, config: EncoderConfig) -> None:
        super().__init__()
        if config.backbone not in BACKBONES:
            raise ValueError(f"unknown backbone {config.backbone!r}; expected one of {sorted(BACKBONES)}")
        spec = BACKBONES[config.backbone]
        self.config = config
        self.backbone = ResNetModel(ResNetConfig(num_channels=6, layer_type="basic", **spec))
        if config.colour_statistics < 0:
            raise ValueError(f"encoder.colour_statistics must be >= 0, not {config.colour_statistics}")
        if not 0 <= config.colour_dims < config.dim or (config.colour_dims and not config.colour_statistics):
            raise ValueError(f"encoder.colour_dims must be in [0, {config.dim}) and needs colour_statistics, "
                             f"not {config.colour_dims}")
        if config.shape_statistics < 0:
            raise ValueError(f"encoder.shape_statistics must be >= 0, not {config.shape_statistics}")
        # shape statistics join the backbone's features: they describe what the backbone sees
        features = spec["hidden_sizes"][-1] + (SHAPE_STATISTICS if config.shape_statistics else 0)
        if config.colour_dims:
            self.head = nn.Linear(features, config.dim - config.colour_dims)
            self.colour_head = nn.Linear(COLOUR_STATISTICS, config.colour_dims)
        else:
            statistics = COLOUR_STATISTICS if config.colour_statistics else 0
            self.head = nn.Linear(features + statistics, config.dim)

    def _resized(self, images: torch.Tensor) -> torch.Tensor:
        if images.ndim != 4 or images.shape[1] != 6:
            raise ValueError(f"encoder input must be (N, 6, S, S), got {tuple(images.shape)}")
        if images.shape[-1] != self.config.image_size or images.shape[-2] != self.config.image_size:
            # antialiased: the training crops were cut at this size with area interpolation, and
            # plain bilinear subsampling of a larger crop (perception cuts 64 px) aliases the stripes
            images = nn.functional.interpolate(images, size=(self.config.image_size,) * 2,
                                               mode="bilinear", align_corners=False, antialias=True)
        return images

    def forward(self, images: torch.Tensor, backbone_images: torch.Tensor | None = None) -> torch.Tensor:
        """(N, 6, S, S) -> (N, dim) box centres (in eval mode with mirror_average, the mean over the
        crops and their mirror images).

        `backbone_images` (training only): what the backbone sees instead of `images`, which then feed
        only the colour statistics (stage 1 shows the backbone recoloured crops, see training.py)."""
        centres = self._centres(images, backbone_images)
        if self.config.mirror_average and not self.training:
            mirrored = None if backbone_images is None else torch.flip(backbone_images, dims=[3])
            centres = 0.5 * (centres + self._centres(torch.flip(images, dims=[3]), mirrored))
        return centres

    def _centres(self, images: torch.Tensor, backbone_images: torch.Tensor | None) -> torch.Tensor:
        images = self._resized(images)
        seen = images if backbone_images is None else self._resized(backbone_images)
        pooled = self.backbone(pixel_values=seen).pooler_output.flatten(1)
        if self.config.shape_statistics:
            pooled = torch.cat([pooled, self.config.shape_statistics * object_shape_statistics(images)], dim=1)
        if not self.config.colour_statistics:
            centre = self.head(pooled)
        else:
            statistics = self.config.colour_statistics * object_colour_statistics(images)
            if self.config.colour_dims:
                centre = torch.cat([self.head(pooled), self.colour_head(statistics)], dim=1)
            else:
                centre = self.head(torch.cat([pooled, statistics], dim=1))
        # tanh keeps centres inside the clamp range without a dead gradient at the boundary
        return CENTRE_LIMIT * 0.5 * torch.tanh(centre)

    def parameter_count(self) -> int:
        return sum(p.numel() for p in self.parameters())
