"""The segmenter as the project ships it: TableSegmenter with the trained seam, piece grouping
and footprint networks in sim_assets/models."""

from __future__ import annotations

from hiviscont.perception.segmenter import SegmenterConfig, TableSegmenter


def shipped_segmenter(config: SegmenterConfig | None = None, footprints=None) -> TableSegmenter:
    """TableSegmenter(config) with the shipped SeamNet, PieceGrouperNet and FootprintNet; a
    `footprints` refiner given replaces the shipped one (training records through its own)."""
    from hiviscont.perception.footprint_net import LearnedFootprints
    from hiviscont.perception.footprint_net import shipped_model_dir as footprint_model_dir
    from hiviscont.perception.piece_grouping import LearnedPieceGrouper
    from hiviscont.perception.piece_grouping import shipped_model_dir as grouper_model_dir
    from hiviscont.perception.seams import LearnedSeams
    from hiviscont.perception.seams import shipped_model_dir as seam_model_dir

    return TableSegmenter(config or SegmenterConfig(), seams=LearnedSeams.load(seam_model_dir()),
                          footprints=footprints or LearnedFootprints.load(footprint_model_dir()),
                          grouper=LearnedPieceGrouper.load(grouper_model_dir()))
