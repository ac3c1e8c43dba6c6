"""Design files in (:mod:`~wheeliso.io.designfile`), reports out (:mod:`~wheeliso.io.reports`),
exports (:mod:`~wheeliso.io.exports`) and the output folder (:mod:`~wheeliso.io.outfolder`)."""
