/**
 * @class   vtkLeavenPieceExchange
 * @brief   the core's PieceExchange over ParaView's MPI processes (internal)
 *
 * The distributed samplers (vtkSurfaceSampler, vtkVolumeBlueNoiseSampler)
 * talk to the other pieces through it: per peer, a length and the bytes each
 * way with the controller's blocking Send/Receive (the lower process of a
 * pair sends first; every process takes its pairs in increasing order of the
 * peer, one global order, so no two wait on each other), then one all-reduce
 * (bitwise or) of the flags. Errors of the controller throw leaven::Error.
 */

#ifndef vtkLeavenPieceExchange_h
#define vtkLeavenPieceExchange_h

#include "support/PieceExchange.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

#include <vector>

class vtkLeavenPieceExchange : public leaven::PieceExchange
{
public:
  explicit vtkLeavenPieceExchange(vtkMultiProcessController* controller)
    : Controller(controller)
  {
  }

  unsigned exchange(const std::vector<int>& peers, const std::vector<std::vector<char>>& outgoing,
    std::vector<std::vector<char>>& incoming, unsigned flags) override
  {
    const int me = this->Controller->GetLocalProcessId();
    incoming.assign(peers.size(), {});
    for (std::size_t i = 0; i < peers.size(); ++i)
    {
      if (me < peers[i])
      {
        this->SendTo(peers[i], outgoing[i]);
        this->ReceiveFrom(peers[i], incoming[i]);
      }
      else
      {
        this->ReceiveFrom(peers[i], incoming[i]);
        this->SendTo(peers[i], outgoing[i]);
      }
    }
    int mine = static_cast<int>(flags), all = 0;
    if (!this->Controller->AllReduce(&mine, &all, 1, vtkCommunicator::BITWISE_OR_OP))
    {
      throw leaven::Error("the MPI all-reduce of the distributed sampling failed");
    }
    return static_cast<unsigned>(all);
  }

private:
  static constexpr int kTag = 31113;

  void SendTo(int peer, const std::vector<char>& buffer)
  {
    const vtkIdType n = static_cast<vtkIdType>(buffer.size());
    if (!this->Controller->Send(&n, 1, peer, kTag) ||
        (n > 0 && !this->Controller->Send(buffer.data(), n, peer, kTag + 1)))
    {
      throw leaven::Error("an MPI send of the distributed sampling failed");
    }
  }

  void ReceiveFrom(int peer, std::vector<char>& buffer)
  {
    vtkIdType n = 0;
    if (!this->Controller->Receive(&n, 1, peer, kTag) || n < 0)
    {
      throw leaven::Error("an MPI receive of the distributed sampling failed");
    }
    buffer.resize(static_cast<std::size_t>(n));
    if (n > 0 && !this->Controller->Receive(buffer.data(), n, peer, kTag + 1))
    {
      throw leaven::Error("an MPI receive of the distributed sampling failed");
    }
  }

  vtkMultiProcessController* Controller;
};

#endif
