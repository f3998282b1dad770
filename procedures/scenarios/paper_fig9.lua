-- The paper's Fig. 9: "Pointing simulation using the estimated attitude variables".
-- The full ground loop (pitch bias, pivot pairs with Eq. 37's estimated roll, torquer
-- polarity from the estimated yaw) acts on the EKF's estimates: this is the default
-- scenario, restated here so that the figure's settings stay pinned if the default moves.
return {
  extends = "koreasat_i2",
  name = "paper_fig9",
  description = "Paper Fig. 9: full ground loop (pitch, pivot, torquer) on the estimated attitude",
  duration = "4d",
  estimator = { enabled = true },
  control = {
    feedback = "estimate",
    pitch = { enabled = true },
    pivot = { enabled = true },
    torquer = { enabled = true },
  },
}
